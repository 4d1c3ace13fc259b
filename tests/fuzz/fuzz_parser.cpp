// libFuzzer target for the formula language and surface files. Any crash,
// hang, sanitizer report or uncaught exception is a failure, and so is:
// - a rejected input whose error has no position inside the input;
// - an accepted formula that does not print and parse back to the same node.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "isocloud/ir/printer.h"
#include "isocloud/parser/parser.h"
#include "isocloud/parser/surface_file.h"

using namespace isocloud;

namespace {

void check_error(const parser::FormulaError& e, const std::string& text) {
  const bool placed = e.span().begin <= text.size() && e.position().line >= 1 && e.position().column >= 1;
  if (!placed || e.message().empty()) std::abort();
}

void fuzz_formula(const std::string& text) {
  const parser::Environment environment{{{"a", 2.0}, {"b", std::nullopt}}};
  ir::Graph g;
  try {
    const ir::NodeId e = parser::parse_formula(g, parser::make_source("fuzz", text), environment);
    const ir::NodeId back = parser::parse_formula(g, parser::make_source("printed", ir::to_formula(g, e)));
    if (back != e) std::abort();
  } catch (const parser::FormulaError& e) {
    check_error(e, text);
  }
}

void fuzz_surface_file(const std::string& text) {
  ir::Graph g;
  try {
    const parser::Surface s = parser::parse_surface_file(parser::make_source("fuzz.surf", text), "fuzz");
    parser::build(s, g, {});
  } catch (const parser::FormulaError& e) {
    check_error(e, text);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz_formula(text);
  fuzz_surface_file(text);
  return 0;
}
