// A surface: a formula with its parameters, viewing box and suggested view,
// from a surface file or typed on the command line.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "isocloud/ir/graph.h"
#include "isocloud/parser/source.h"

namespace isocloud::parser {

class SurfaceLibrary;
struct Environment;

struct Box {
  std::array<double, 3> lo{-2, -2, -2};
  std::array<double, 3> hi{2, 2, 2};
};

// Degrees: azimuth about the z axis from the x axis, elevation above the xy plane.
struct View {
  double azimuth = 30;
  double elevation = 20;
};

struct ParameterDecl {
  std::string name;
  Span name_span;
  std::optional<Span> value;  // a constant expression, which may use earlier parameters
};

struct Surface {
  std::string name;  // empty for a formula typed on the command line
  std::string title;
  std::string description;
  std::string reference;  // where the equation comes from
  Box box;
  View view;
  // The box is that of the first surface the formula names (@name): a front
  // end may widen it where the formula's zero set outgrows it.
  bool box_from_named_surface = false;
  std::vector<ParameterDecl> parameters;
  SourcePtr text;  // the whole file, or the formula itself
  Span formula;    // the definitions and the formula within `text`
};

// A parameter value from the command line, `-D name=value`; the value is a
// constant expression ("4", "sqrt(3)", "pi/2").
struct Override {
  std::string name;
  SourcePtr text;  // "name=value", for positioned errors
  Span value;
};

// Splits "name=value"; throws FormulaError when it is not of that shape.
Override parse_override(std::string_view assignment);

// A surface for a formula given as text; each override declares a parameter.
Surface formula_surface(std::string formula, const std::vector<Override>& overrides);

// The value of every parameter, in declaration order: the override where one
// is given, otherwise the declared default (missing when there is none).
// Throws FormulaError for an override naming no parameter of a named surface.
std::vector<std::pair<std::string, std::optional<double>>> parameter_values(
    const Surface& surface, const std::vector<Override>& overrides);

// Parses the surface's formula into `graph` with its parameter values;
// `library` resolves the surfaces it names (@name; null: none may be named).
ir::NodeId build(const Surface& surface, ir::Graph& graph, const std::vector<Override>& overrides,
                 const SurfaceLibrary* library = nullptr);

// Parses a surface named inside a formula (@name) into `graph`: the value of
// each of its parameters is that of the enclosing formula's parameter of the
// same name where that has one, else its own default.
ir::NodeId build_inside(const Surface& surface, ir::Graph& graph, const Environment& enclosing);

}  // namespace isocloud::parser
