// The engine's rule for NaN and infinite values (docs/algorithm.md,
// "Undefined and infinite values"): undefined everywhere is empty, a pole is
// not a zero, and a surface on the boundary of f's domain is kept.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "isocloud/parser/parser.h"
#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/surface_compiler.h"

using namespace isocloud;

namespace {

constexpr runtime::ExclusionTest every_test[] = {runtime::ExclusionTest::Interval, runtime::ExclusionTest::Affine,
                                                  runtime::ExclusionTest::MeanValue};

runtime::PointCloud points_of(const std::string& formula, runtime::ExclusionTest test, int depth, double half_width) {
  ir::Graph graph;
  const ir::NodeId f = parser::parse_formula(graph, parser::make_source("test", formula));
  runtime::EngineOptions options;
  options.box = {{-half_width, -half_width, -half_width}, {half_width, half_width, half_width}};
  options.depth = depth;
  return runtime::generate(runtime::compile_surface(graph, f, test), options);
}

bool finite(const runtime::CloudPoint& p) {
  return std::isfinite(p.position[0]) && std::isfinite(p.position[1]) && std::isfinite(p.position[2]);
}

}  // namespace

TEST_CASE("a formula undefined everywhere gives no point") {
  for (const char* formula : {"0/0", "0/0 + x", "log(-1 - x^2)", "sqrt(-1) + x"}) {
    for (runtime::ExclusionTest test : every_test) CHECK_MESSAGE(points_of(formula, test, 4, 1).points.empty(), std::string(formula) << " with test " << static_cast<int>(test) << ": " << points_of(formula, test, 4, 1).points.size());
  }
}

TEST_CASE("a pole is not a zero: 1/x has no point, on the lattice or off it") {
  for (const char* formula : {"1/x", "1/(x - 0.3)", "1/(x^2 + y^2 - 0.25)"}) {
    for (runtime::ExclusionTest test : every_test) CHECK_MESSAGE(points_of(formula, test, 6, 1).points.empty(), std::string(formula) << " with test " << static_cast<int>(test) << ": " << points_of(formula, test, 4, 1).points.size());
  }
}

TEST_CASE("tan's points lie on its zeros, none on its poles, and all are finite") {
  const double half_width = 2, h = 2 * half_width / 64;
  for (runtime::ExclusionTest test : every_test) {
    const runtime::PointCloud cloud = points_of("tan(x)", test, 6, half_width);
    CHECK(cloud.points.size() >= 64 * 64);  // the plane x = 0
    int off = 0;
    for (const runtime::CloudPoint& p : cloud.points) off += !finite(p) || !(std::fabs(p.position[0]) < h);
    CHECK(off == 0);
  }
}

TEST_CASE("a surface on the boundary of f's domain is kept, and the boundary alone is no surface") {
  const double h = 2.0 / 32;
  for (runtime::ExclusionTest test : every_test) {
    // zero exactly where f stops being defined: the unit sphere
    const runtime::PointCloud ball = points_of("sqrt(1 - x^2 - y^2 - z^2)", test, 5, 1);
    const runtime::PointCloud sphere = points_of("x^2 + y^2 + z^2 - 1", test, 5, 1);
    CHECK(ball.points.size() >= sphere.points.size() / 2);
    int off = 0;
    for (const runtime::CloudPoint& p : ball.points)
      off += !finite(p) || !(std::fabs(std::hypot(p.position[0], p.position[1], p.position[2]) - 1) < 2 * h);
    CHECK(off == 0);
    // defined for x >= 0 and -0.5 at x = 0: its only zero is the plane x = 0.25
    const runtime::PointCloud root = points_of("sqrt(x) - 0.5", test, 5, 1);
    CHECK(root.points.size() >= 32 * 32);
    off = 0;
    for (const runtime::CloudPoint& p : root.points) off += !finite(p) || !(std::fabs(p.position[0] - 0.25) < h);
    CHECK(off == 0);
  }
}
