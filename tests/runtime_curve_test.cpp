// The engine on curves f = g = 0 with known answers.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "isocloud/parser/parser.h"
#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/surface_compiler.h"

using namespace isocloud;

namespace {

// Two surfaces from formulas, compiled with the mean-value test.
struct Curve {
  ir::Graph graph;
  runtime::SurfaceFunctions f, g;
  Curve(const std::string& first, const std::string& second)
      : f(compile(first)), g(compile(second)) {}
  runtime::SurfaceFunctions compile(const std::string& formula) {
    const ir::NodeId root = parser::parse_formula(graph, parser::make_source("test", formula));
    return runtime::compile_surface(graph, root, runtime::ExclusionTest::MeanValue);
  }
  runtime::ImplicitSet set() const { return {{std::cref(f), std::cref(g)}, runtime::ObjectKind::Curve, 3}; }
};

runtime::EngineOptions options_for(double half_width, int depth) {
  runtime::EngineOptions options;
  options.box = {{-half_width, -half_width, -half_width}, {half_width, half_width, half_width}};
  options.depth = depth;
  return options;
}

}  // namespace

TEST_CASE("two unit spheres 1 apart meet in the circle of radius sqrt(3)/2 in the plane x = 1/2") {
  Curve spheres("x^2 + y^2 + z^2 - 1", "(x - 1)^2 + y^2 + z^2 - 1");
  const double radius = std::sqrt(3.0) / 2;
  for (int depth : {5, 6, 7}) {
    CAPTURE(depth);
    const runtime::EngineOptions options = options_for(1.5, depth);
    const runtime::PointCloud cloud = runtime::generate(spheres.set(), options);
    const double h = 3.0 / std::ldexp(1.0, depth);
    const double diagonal = std::sqrt(3.0) * h;
    const int bins = static_cast<int>(std::floor(2 * std::numbers::pi * radius / (2 * h)));
    std::set<int> filled;
    for (const auto& p : cloud.points) {
      const double rho = std::hypot(p.position[1], p.position[2]);
      const double off = std::hypot(p.position[0] - 0.5, rho - radius);
      if (off > diagonal) FAIL_CHECK("a point " << off / h << " nodes off the circle");
      CHECK(p.kind == runtime::ObjectKind::Curve);
      CHECK(p.object == 3);
      CHECK(p.depth == depth);
      CHECK((p.flags & runtime::Singular) == 0);  // the spheres cross at 60 degrees
      // the normal is the unit tangent: perpendicular to the x axis and to the radius
      const double radial = (p.normal[1] * p.position[1] + p.normal[2] * p.position[2]) / rho;
      CHECK(std::fabs(p.normal[0]) < 1e-3);
      CHECK(std::fabs(radial) < 1e-3);
      CHECK(std::hypot(p.normal[0], p.normal[1], p.normal[2]) == doctest::Approx(1.0).epsilon(1e-5));
      const double angle = std::atan2(p.position[2], p.position[1]) + std::numbers::pi;
      filled.insert(std::min(bins - 1, static_cast<int>(angle / (2 * std::numbers::pi) * bins)));
    }
    CHECK(static_cast<int>(filled.size()) == bins);
  }
}

TEST_CASE("a sphere and a plane tangent to it meet in one point, which is found and marked singular") {
  // The sphere of radius 0.6 about (0.013, -0.021, 0) touches z = 0.6 at one point.
  Curve touching("(x - 0.013)^2 + (y + 0.021)^2 + z^2 - 0.36", "z - 0.6");
  for (int depth : {5, 7}) {
    CAPTURE(depth);
    const runtime::PointCloud cloud = runtime::generate(touching.set(), options_for(1.0, depth));
    const double h = 2.0 / std::ldexp(1.0, depth);
    REQUIRE(!cloud.points.empty());
    for (const auto& p : cloud.points) {
      CHECK(std::hypot(p.position[0] - 0.013, p.position[1] + 0.021, p.position[2] - 0.6) < 0.01 * h);
      CHECK((p.flags & runtime::Singular) != 0);
    }
  }
}

TEST_CASE("a cylinder and a plane tangent along a line: the whole line is found") {
  // The cylinder y^2 + z^2 = 0.25 touches z = 0.5 along the line y = 0, z = 0.5.
  Curve touching("(y - 0.011)^2 + z^2 - 0.25", "z - 0.5");
  const int depth = 6;
  const double h = 2.0 / std::ldexp(1.0, depth);
  const runtime::PointCloud cloud = runtime::generate(touching.set(), options_for(1.0, depth));
  std::set<long> cells;
  for (const auto& p : cloud.points) {
    CHECK(std::hypot(p.position[1] - 0.011, p.position[2] - 0.5) < 0.01 * h);
    cells.insert(std::lround(std::floor(p.position[0] / h)));
  }
  for (long c = -31; c < 31; ++c) CHECK(cells.contains(c));
}

TEST_CASE("a set is one function of kind Surface or two of kind Curve") {
  Curve spheres("x^2 + y^2 + z^2 - 1", "(x - 1)^2 + y^2 + z^2 - 1");
  runtime::ImplicitSet wrong = spheres.set();
  wrong.kind = runtime::ObjectKind::Surface;
  CHECK_THROWS_AS(runtime::generate(wrong, options_for(1.5, 5)), std::invalid_argument);
  wrong.functions.pop_back();
  CHECK_NOTHROW(runtime::generate(wrong, options_for(1.5, 5)));
}
