#include "formula_options.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "isocloud/parser/parser.h"

namespace isocloud::cli {

namespace fs = std::filesystem;

void FormulaOptions::add_to(CLI::App& command) {
  command.add_option("formula", formula, "a formula such as \"x^2 + y^2 + z^2 - 1\", a surface name, or a .surf file")
      ->required();
  command.add_option("-D,--define", defines, "give a parameter a value (a constant expression)")
      ->type_name("NAME=VALUE");
}

parser::SurfaceLibrary standard_library() {
  std::vector<fs::path> folders;
  if (const char* path = std::getenv("ISOCLOUD_SURFACE_PATH")) {
    std::string list = path;
    for (std::size_t start = 0; start <= list.size();) {
      const std::size_t colon = std::min(list.find(':', start), list.size());
      if (colon > start) folders.emplace_back(list.substr(start, colon - start));
      start = colon + 1;
    }
  }
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  if (!error) folders.push_back(program.parent_path().parent_path() / "share" / "isocloud" / "surfaces");
  folders.emplace_back(ISOCLOUD_SOURCE_SURFACES);
  return parser::SurfaceLibrary(std::move(folders));
}

LoadedFormula load(const FormulaOptions& options) {
  std::vector<parser::Override> overrides;
  for (const std::string& define : options.defines) overrides.push_back(parser::parse_override(define));
  LoadedFormula loaded;
  loaded.surface = parser::resolve_surface(options.formula, standard_library(), overrides);
  loaded.root = parser::build(loaded.surface, loaded.graph, overrides);
  return loaded;
}

std::array<double, 3> parse_point(const std::string& text, const std::string& option) {
  const parser::SourcePtr source = parser::make_source(option, text);
  std::array<double, 3> point{};
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = i < 2 ? text.find(',', start) : text.size();
    if (comma == std::string::npos)
      throw parser::FormulaError(source, {start, text.size()}, "expected three coordinates X,Y,Z");
    point[i] = parser::parse_constant(source, start, comma, parser::Environment{});
    start = comma + 1;
  }
  return point;
}

std::string format_value(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.15g", value);
  return buffer;
}

std::string format_seconds(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f s", seconds);
  return buffer;
}

}  // namespace isocloud::cli
