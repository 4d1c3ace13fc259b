// What every formula-taking subcommand shares: the FORMULA argument (a formula,
// a surface name or a surface file) and its -D parameter values.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "isocloud/ir/graph.h"
#include "isocloud/parser/library.h"

namespace isocloud::cli {

struct FormulaOptions {
  std::string formula;
  std::vector<std::string> defines;

  void add_to(CLI::App& command);
};

struct LoadedFormula {
  parser::Surface surface;
  ir::Graph graph;
  ir::NodeId root = 0;
};

// Resolves and parses the formula; throws FormulaError or std::runtime_error.
LoadedFormula load(const FormulaOptions& options);

// The surface folders: $ISOCLOUD_SURFACE_PATH (colon-separated), the installed
// share/isocloud/surfaces next to the program, then the source tree's examples.
parser::SurfaceLibrary standard_library();

// "X,Y,Z" with each coordinate a constant expression.
std::array<double, 3> parse_point(const std::string& text, const std::string& option);

// Numbers as printed by the commands: 15 significant digits.
std::string format_value(double value);

// Durations as the commands report them: milliseconds' precision.
std::string format_seconds(double seconds);

}  // namespace isocloud::cli
