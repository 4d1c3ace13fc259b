// Surfaces named inside formulas (@name), and curvature functions nested to
// any depth under the graph limit.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "isocloud/ir/interpreter.h"
#include "isocloud/ir/tape.h"
#include "isocloud/parser/library.h"
#include "isocloud/parser/parser.h"
#include "isocloud/parser/surface_file.h"
#include "support/finite_difference.h"
#include "support/library.h"

using namespace isocloud;

namespace {

ir::NodeId parse_with_library(ir::Graph& g, const std::string& formula, const std::vector<std::string>& defines = {}) {
  std::vector<parser::Override> overrides;
  for (const std::string& d : defines) overrides.push_back(parser::parse_override(d));
  const parser::SurfaceLibrary library = testing::source_library();
  return parser::build(parser::resolve_surface(formula, library, overrides), g, overrides, &library);
}

parser::FormulaError error_of(const std::string& formula) {
  ir::Graph g;
  try {
    parse_with_library(g, formula);
  } catch (const parser::FormulaError& e) {
    return e;
  }
  FAIL("no error for: " << formula);
  throw;
}

double evaluate(const ir::Graph& g, ir::NodeId f, const std::array<double, 3>& p) {
  return ir::Interpreter(ir::Tape(g, std::vector<ir::NodeId>{f}))(p[0], p[1], p[2]);
}

// det of a 4x4 matrix by elimination with partial pivoting.
double det4(std::array<std::array<double, 4>, 4> m) {
  double det = 1;
  for (std::size_t c = 0; c < 4; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < 4; ++r) {
      if (std::abs(m[r][c]) > std::abs(m[pivot][c])) pivot = r;
    }
    if (pivot != c) {
      std::swap(m[pivot], m[c]);
      det = -det;
    }
    if (m[c][c] == 0) return 0;
    det *= m[c][c];
    for (std::size_t r = c + 1; r < 4; ++r) {
      const double factor = m[r][c] / m[c][c];
      for (std::size_t k = c; k < 4; ++k) m[r][k] -= factor * m[c][k];
    }
  }
  return det;
}

}  // namespace

TEST_CASE("@name is the same graph node as the named surface's own formula") {
  for (const char* name : {"torus", "boy", "steiner", "bohemian-star", "chmutov8-expanded"}) {
    ir::Graph g;
    const ir::NodeId own = testing::load_surface(g, name).root;
    CHECK(parse_with_library(g, std::string("@") + name) == own);
    CHECK(parse_with_library(g, std::string("@") + name + " - 0.1") == g.sub(own, g.constant(0.1)));
  }
  ir::Graph g;
  const ir::NodeId own = testing::load_surface(g, "sphere").root;
  CHECK(parse_with_library(g, "@\"" ISOCLOUD_SOURCE_SURFACES "/sphere.surf\"") == own);
}

TEST_CASE("-D values reach the parameters of a named surface of the same name") {
  ir::Graph g;
  const auto file = testing::source_library().find("torus");
  REQUIRE(file);
  const std::vector<parser::Override> r3 = {parser::parse_override("R=3")};
  const ir::NodeId own = parser::build(parser::read_surface_file(*file), g, r3);
  CHECK(parse_with_library(g, "@torus", {"R=3"}) == own);
  CHECK(parse_with_library(g, "@torus") != own);
}

TEST_CASE("an unknown @name is positioned and suggests the nearest surface") {
  const parser::FormulaError e = error_of("gauss(@tors) + 1");
  CHECK(e.position().line == 1);
  CHECK(e.position().column == 7);
  CHECK(e.message().find("unknown surface 'tors'; did you mean '@torus'?") != std::string::npos);
  CHECK(error_of("@\"/no/such/file.surf\"").message().find("no surface file") != std::string::npos);
  CHECK(error_of("x + @").message().find("expected a surface name") != std::string::npos);
}

TEST_CASE("a library that refuses files reads library surfaces but no surface file by path") {
  parser::SurfaceLibrary library = testing::source_library();
  const std::string torus = (library.folders().front() / "torus.surf").string();
  CHECK(parser::resolve_surface(torus, library, {}).name == "torus");
  library.refuse_files();
  CHECK(!library.reads_files());
  CHECK(parser::resolve_surface("torus", library, {}).name == "torus");
  CHECK_THROWS_WITH_AS(parser::resolve_surface(torus, library, {}), doctest::Contains("surface files are not read here"),
                       std::runtime_error);
  ir::Graph g;
  const parser::Surface formula = parser::resolve_surface("@\"" + torus + "\" + z", library, {});
  try {
    parser::build(formula, g, {}, &library);
    FAIL("a quoted path was read");
  } catch (const parser::FormulaError& e) {
    CHECK(e.position().column == 1);
    CHECK(e.message().find("surface files are not read here") != std::string::npos);
  }
  CHECK_NOTHROW(parser::build(parser::resolve_surface("@torus + z", library, {}), g, {}, &library));
}

TEST_CASE("a surface that names itself is refused") {
  const auto path = std::filesystem::temp_directory_path() / "isocloud-self-naming.surf";
  std::ofstream(path) << "---\n@\"" << path.string() << "\" + 1\n";
  const parser::FormulaError e = error_of("@\"" + path.string() + "\"");
  CHECK(e.message().find("names itself") != std::string::npos);
  std::filesystem::remove(path);
}

TEST_CASE("a formula naming a surface takes that surface's box, a plain formula keeps the default") {
  const parser::SurfaceLibrary library = testing::source_library();
  const parser::Surface named = parser::resolve_surface("gauss(@boy) + gauss(@sphere)", library, {});
  const parser::Surface boy = parser::read_surface_file(*library.find("boy"));
  CHECK(named.box_from_named_surface);
  CHECK(named.box.lo == boy.box.lo);
  CHECK(named.box.hi == boy.box.hi);
  const parser::Surface plain = parser::resolve_surface("x^2 + y^2 + z^2 - 1", library, {});
  CHECK_FALSE(plain.box_from_named_surface);
  CHECK_FALSE(parser::read_surface_file(*library.find("boy")).box_from_named_surface);
}

TEST_CASE("gauss nests three deep: the sphere's iterates are 1/r^2 - 1") {
  // Every level set of |p|^2 - 1 is a sphere, so each iterate has K = 1/|p|^2.
  ir::Graph g;
  const ir::NodeId third = parse_with_library(g, "gauss(gauss(gauss(@sphere) - 1) - 1) - 1");
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> t(-2, 2);
  for (int i = 0; i < 30; ++i) {
    const std::array<double, 3> p = {t(rng), t(rng), t(rng)};
    const double r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    CHECK(evaluate(g, third, p) == doctest::Approx(1 / r2 - 1).epsilon(1e-7));
  }
}

TEST_CASE("the curvature of a curvature surface matches finite differences of the inner one") {
  // K = -det [[H, g], [g^T, 0]] / |g|^4, with g and H of K(torus) by differences.
  ir::Graph g;
  const ir::NodeId inner = parse_with_library(g, "gauss(@torus)");
  const ir::NodeId outer = parse_with_library(g, "gauss(gauss(@torus))");
  ir::Interpreter k(ir::Tape(g, std::vector<ir::NodeId>{inner}));
  const testing::ScalarField field = [&](double x, double y, double z) { return k(x, y, z); };
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> t(-1.4, 1.4);
  int checked = 0;
  for (int i = 0; i < 40; ++i) {
    const std::array<double, 3> p = {t(rng), t(rng), t(rng)};
    std::array<std::array<double, 4>, 4> bordered{};
    bool usable = true;
    for (int a = 0; a < 3 && usable; ++a) {
      const auto ga = testing::central_difference(field, p, a, 1e-3);
      usable = ga.has_value();
      if (usable) bordered[3][static_cast<std::size_t>(a)] = bordered[static_cast<std::size_t>(a)][3] = *ga;
      for (int b = 0; b < 3 && usable; ++b) {
        const testing::ScalarField along_b = [&](double x, double y, double z) {
          return testing::central_difference(field, {x, y, z}, b, 1e-3, 1).value_or(NAN);
        };
        const auto h = testing::central_difference(along_b, p, a, 1e-2, 1e-5);
        usable = h.has_value();
        if (usable) bordered[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = *h;
      }
    }
    if (!usable) continue;
    const double n2 = bordered[3][0] * bordered[3][0] + bordered[3][1] * bordered[3][1] + bordered[3][2] * bordered[3][2];
    const double expected = -det4(bordered) / (n2 * n2);
    if (!std::isfinite(expected) || n2 < 1e-3) continue;
    CHECK(evaluate(g, outer, p) == doctest::Approx(expected).epsilon(1e-4).scale(1));
    ++checked;
  }
  CHECK(checked >= 20);
}

TEST_CASE("an explosive nesting is refused at the graph limit, positioned, naming the limit") {
  const parser::FormulaError e = error_of("gauss(gauss(gauss(gauss(gauss(gauss(@boy))))))");
  CHECK((e.position().column - 1) % 6 == 0);  // at one of the calls
  CHECK(e.message().find(std::to_string(parser::max_graph_nodes) + " DAG nodes") != std::string::npos);
}
