// The formula language: definitions, then one expression or equation, parsed
// straight into an IR graph. The grammar is in docs/formula-language.md.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "isocloud/ir/graph.h"
#include "isocloud/parser/source.h"

namespace isocloud::parser {

class SurfaceLibrary;

// Names a formula may use beyond x, y, z, pi, e and the functions.
struct Environment {
  // Declared parameters; one without a value is an error where it is used.
  std::map<std::string, std::optional<double>, std::less<>> parameters;
  // Parameter values are constants: x, y and z are refused.
  bool constant_only = false;
  // Where @name finds the surfaces a formula names; null: @name is refused.
  const SurfaceLibrary* library = nullptr;
  // The named surfaces being parsed around this formula, outermost first
  // (a surface that names itself is refused).
  std::vector<std::string> enclosing = {};
};

// Parses source->text[begin, end). Throws FormulaError, positioned in the
// source, on any malformed or meaningless input.
ir::NodeId parse_formula(ir::Graph& graph, const SourcePtr& source, const Environment& environment,
                         std::size_t begin, std::size_t end);
ir::NodeId parse_formula(ir::Graph& graph, const SourcePtr& source, const Environment& environment = {});

// A constant expression such as a parameter value ("sqrt(3)", "2*pi"), which
// may use the parameters in `environment` that have values.
double parse_constant(const SourcePtr& source, std::size_t begin, std::size_t end, const Environment& environment);

// x, y, z, pi, e, let and the function names: not available as parameter or definition names.
bool is_reserved_name(std::string_view name);

// Whether `name` has the shape of an identifier of the language.
bool is_identifier(std::string_view name);

// Nesting deeper than this (parentheses, signs, exponents) is refused.
inline constexpr int max_nesting = 256;

// A formula whose graph (derivatives of curvature functions included) grows
// beyond this many nodes is refused, where it grows: this is what bounds the
// nesting of gauss() and mean(), each level of which takes second derivatives
// of the one inside.
inline constexpr std::size_t max_graph_nodes = 2'000'000;
// How many times one curvature level may multiply its argument's size: a
// gauss() or mean() whose argument times this passes max_graph_nodes is refused at once.
inline constexpr std::size_t curvature_growth = 20;

}  // namespace isocloud::parser
