// Surface files, parameter values and what a formula argument resolves to.
#include <doctest/doctest.h>

#include <cmath>

#include "isocloud/ir/interpreter.h"
#include "isocloud/parser/library.h"
#include "isocloud/parser/surface_file.h"
#include "support/library.h"

using namespace isocloud;

namespace {

const char* const cyclide_like =
    "# a test surface\n"
    "name: test-surface\n"
    "title: A test\n"
    "description: first line\n"
    "  and its continuation\n"
    "box: -5 3 -4 4 -4, 4\n"
    "view: 10 20\n"
    "param: a = 2\n"
    "param: b = sqrt(a^2 - 1)\n"
    "param: k\n"
    "---\n"
    "let s = x^2 + y^2;\n"
    "s - a b k\n";

parser::Surface surface_from(const std::string& text) {
  return parser::parse_surface_file(parser::make_source("test.surf", text), "fallback");
}

template <class F>
parser::FormulaError error_of(F&& f) {
  try {
    f();
  } catch (const parser::FormulaError& e) {
    return e;
  }
  FAIL("no error");
  throw;
}

}  // namespace

TEST_CASE("a surface file's header") {
  const parser::Surface s = surface_from(cyclide_like);
  CHECK(s.name == "test-surface");
  CHECK(s.title == "A test");
  CHECK(s.description == "first line and its continuation");
  CHECK(s.box.lo == std::array<double, 3>{-5, -4, -4});
  CHECK(s.box.hi == std::array<double, 3>{3, 4, 4});
  CHECK(s.view.azimuth == 10);
  CHECK(s.view.elevation == 20);
  REQUIRE(s.parameters.size() == 3);
  CHECK(s.parameters[2].name == "k");
  CHECK(!s.parameters[2].value);
  CHECK(surface_from("box: -1 1\n---\nx").box.lo == std::array<double, 3>{-1, -1, -1});
  CHECK(surface_from("---\nx").name == "fallback");
}

TEST_CASE("parameter defaults may use earlier parameters, and -D overrides them") {
  const parser::Surface s = surface_from(cyclide_like);
  const auto values = parser::parameter_values(s, {parser::parse_override("k=2")});
  CHECK(*values[1].second == doctest::Approx(std::sqrt(3.0)));
  ir::Graph g;
  const ir::NodeId f = parser::build(s, g, {parser::parse_override("k=2"), parser::parse_override("a=3")});
  // b follows the overridden a: sqrt(9 - 1)
  CHECK(ir::evaluate(g, f, 1, 1, 0) == doctest::Approx(2 - 3 * std::sqrt(8.0) * 2));
}

TEST_CASE("errors in a surface file point into the file") {
  const parser::FormulaError missing_k = error_of([] {
    ir::Graph g;
    parser::build(surface_from(cyclide_like), g, {});
  });
  CHECK(missing_k.position().line == 13);
  CHECK(missing_k.position().column == 9);
  CHECK(missing_k.message().find("parameter 'k' has no value") != std::string::npos);

  const parser::FormulaError bad_formula = error_of([] {
    ir::Graph g;
    parser::build(surface_from("title: t\n---\nx^2 +\n  y^ * 2\n"), g, {});
  });
  CHECK(bad_formula.position().line == 4);
  CHECK(bad_formula.position().column == 6);
  CHECK(std::string(bad_formula.what()).starts_with("test.surf:4:6: error: missing operand before '*'"));

  const parser::FormulaError key = error_of([] { surface_from("titel: t\n---\nx"); });
  CHECK(key.message() == "unknown key 'titel'; did you mean 'title'?");
  CHECK(error_of([] { surface_from("box: 1 -1\n---\nx"); }).message().find("lower bound") != std::string::npos);
  CHECK(error_of([] { surface_from("box: 1 2 3\n---\nx"); }).position().column == 6);
  CHECK(error_of([] { surface_from("box: -1 q\n---\nx"); }).position().column == 9);
  CHECK(error_of([] { surface_from("title: no formula\n"); }).message().find("'---'") != std::string::npos);
  CHECK(error_of([] { surface_from("param: x = 1\n---\nx"); }).message().find("built-in") != std::string::npos);
}

TEST_CASE("a key given twice and a second '---' line are refused where they are (issue 15, item 12)") {
  const parser::FormulaError twice = error_of([] { surface_from("box: -1 1\ntitle: t\nbox: -2 2\n---\nx"); });
  CHECK(twice.message() == "'box' is given twice in the header");
  CHECK(twice.position().line == 3);
  CHECK(twice.position().column == 1);
  CHECK_NOTHROW(surface_from("param: a = 1\nparam: b = 2\n---\na x + b"));
  const parser::FormulaError second = error_of([] { surface_from("title: t\n---\nx^2\n  ---  \n+ y"); });
  CHECK(second.message().find("a second '---' line") != std::string::npos);
  CHECK(second.position().line == 4);
  CHECK(second.position().column == 3);
  CHECK_NOTHROW(surface_from("title: t\n---\nx - - - y\n"));
}

TEST_CASE("a parameter value must be constant") {
  const parser::FormulaError e = error_of([] {
    ir::Graph g;
    parser::build(surface_from("param: a = 2 y\n---\nx - a"), g, {});
  });
  CHECK(e.position().line == 1);
  CHECK(e.message().find("cannot use 'y'") != std::string::npos);
}

TEST_CASE("-D values: shape, names and targets") {
  CHECK(parser::parse_override("eps1=3").name == "eps1");
  CHECK(error_of([] { parser::parse_override("a"); }).message() == "expected name=value after -D");
  CHECK(error_of([] { parser::parse_override("pi=3"); }).message().find("built-in") != std::string::npos);
  CHECK(error_of([] { parser::parse_override("2a=3"); }).message().find("not a parameter name") != std::string::npos);
  const parser::FormulaError unknown = error_of([] {
    parser::parameter_values(surface_from("name: s\nparam: r = 1\n---\nx - r"), {parser::parse_override("q=1")});
  });
  CHECK(unknown.message() == "surface 's' has no parameter 'q' (its parameters: r)");
  const parser::FormulaError bad_value = error_of([] {
    parser::parameter_values(surface_from("param: r = 1\n---\nx - r"), {parser::parse_override("r=1+")});
  });
  CHECK(bad_value.position().column == 5);
}

TEST_CASE("a formula argument: surface name, surface file, or formula") {
  const parser::SurfaceLibrary library = testing::source_library();
  CHECK(parser::resolve_surface("steiner", library, {}).name == "steiner");
  CHECK(parser::resolve_surface(ISOCLOUD_SOURCE_SURFACES "/mitre.surf", library, {}).name == "mitre");
  const parser::Surface formula = parser::resolve_surface("x^2 + a", library, {parser::parse_override("a=1")});
  CHECK(formula.name.empty());
  REQUIRE(formula.parameters.size() == 1);
  CHECK(parser::resolve_surface("x/2", library, {}).name.empty());
  const parser::FormulaError near = error_of([&] { parser::resolve_surface("stiener", library, {}); });
  CHECK(near.message().find("did you mean 'steiner'?") != std::string::npos);
  CHECK_THROWS_AS(parser::resolve_surface("missing.surf", library, {}), std::runtime_error);
}
