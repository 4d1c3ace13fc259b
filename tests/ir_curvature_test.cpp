// Gaussian and mean curvature against closed forms and an independent formula.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "isocloud/ir/curvature.h"
#include "isocloud/ir/interpreter.h"
#include "support/finite_difference.h"

using namespace isocloud;

namespace {

ir::NodeId sphere(ir::Graph& g, double r) {
  const ir::NodeId r2 = g.add(g.add(g.pow_int(g.x(), 2), g.pow_int(g.y(), 2)), g.pow_int(g.z(), 2));
  return g.sub(r2, g.constant(r * r));
}

ir::NodeId torus(ir::Graph& g, double big, double small) {
  const ir::NodeId r2 = g.add(g.add(g.pow_int(g.x(), 2), g.pow_int(g.y(), 2)), g.pow_int(g.z(), 2));
  const ir::NodeId rho2 = g.add(g.pow_int(g.x(), 2), g.pow_int(g.y(), 2));
  return g.sub(g.pow_int(g.add(r2, g.constant(big * big - small * small)), 2), g.mul(g.constant(4 * big * big), rho2));
}

std::array<double, 3> random_direction(std::mt19937& rng) {
  std::normal_distribution<double> n;
  std::array<double, 3> v = {n(rng), n(rng), n(rng)};
  const double len = std::hypot(v[0], v[1], v[2]);
  for (double& c : v) c /= len;
  return v;
}

double det3(const std::array<std::array<double, 3>, 3>& m) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

}  // namespace

TEST_CASE("a sphere of radius r has K = 1/r^2 and H = 1/r everywhere on it") {
  std::mt19937 rng(31);
  for (double r : {0.5, 1.0, 3.0}) {
    ir::Graph g;
    ir::Differentiator d(g);
    const ir::NodeId f = sphere(g, r);
    const ir::NodeId k = ir::gaussian_curvature(d, f);
    const ir::NodeId h = ir::mean_curvature(d, f);
    for (int i = 0; i < 100; ++i) {
      const auto u = random_direction(rng);
      CHECK(ir::evaluate(g, k, r * u[0], r * u[1], r * u[2]) == doctest::Approx(1 / (r * r)).epsilon(1e-12));
      CHECK(ir::evaluate(g, h, r * u[0], r * u[1], r * u[2]) == doctest::Approx(1 / r).epsilon(1e-12));
    }
  }
}

TEST_CASE("a plane has zero curvature") {
  ir::Graph g;
  ir::Differentiator d(g);
  const ir::NodeId plane = g.add(g.add(g.mul(g.constant(2), g.x()), g.mul(g.constant(-3), g.y())), g.z());
  CHECK(ir::gaussian_curvature(d, plane) == g.constant(0));
  CHECK(ir::mean_curvature(d, plane) == g.constant(0));
}

TEST_CASE("a cylinder has zero Gaussian curvature as a constant, although its partial derivatives are partial") {
  ir::Graph g;
  ir::Differentiator d(g);
  // K's numerator is a sum of products with the structural zeros d/dz and
  // d2/dz2; the logarithm makes every other factor partial.
  const ir::NodeId r2 = g.add(g.pow_int(g.x(), 2), g.pow_int(g.y(), 2));
  const ir::NodeId cylinder = g.sub(g.apply(ir::Op::Log, r2), g.constant(0.5));
  CHECK(ir::gaussian_curvature(d, cylinder) == g.constant(0));
  CHECK(ir::gaussian_curvature(d, g.sub(r2, g.constant(1))) == g.constant(0));
}

TEST_CASE("a torus has the known curvature at its outer and inner equators") {
  const double big = 2.0, small = 0.5;
  ir::Graph g;
  ir::Differentiator d(g);
  const ir::NodeId f = torus(g, big, small);
  const ir::NodeId k = ir::gaussian_curvature(d, f);
  const ir::NodeId h = ir::mean_curvature(d, f);
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI);
  for (int i = 0; i < 20; ++i) {
    const double phi = angle(rng), c = std::cos(phi), s = std::sin(phi);
    const double outer = big + small, inner = big - small;
    CHECK(ir::evaluate(g, k, outer * c, outer * s, 0) == doctest::Approx(1 / (small * outer)));
    CHECK(ir::evaluate(g, k, inner * c, inner * s, 0) == doctest::Approx(-1 / (small * inner)));
    CHECK(ir::evaluate(g, h, outer * c, outer * s, 0) == doctest::Approx((1 / small + 1 / outer) / 2));
    CHECK(ir::evaluate(g, h, inner * c, inner * s, 0) == doctest::Approx((1 / small - 1 / inner) / 2));
  }
}

TEST_CASE("K agrees with the bordered-Hessian formula computed by finite differences") {
  // K = -det [[H, g], [g^T, 0]] / |g|^4, with g and H from differences of f alone.
  ir::Graph g;
  ir::Differentiator d(g);
  const ir::NodeId f = torus(g, 1.3, 0.6);
  const ir::NodeId k = ir::gaussian_curvature(d, f);
  ir::Interpreter value(ir::Tape(g, std::vector<ir::NodeId>{f}));
  const ir::Gradient grad = d.gradient(f);
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> t(-1.5, 1.5);
  for (int i = 0; i < 50; ++i) {
    const std::array<double, 3> p = {t(rng), t(rng), t(rng)};
    std::array<double, 3> gv{};
    std::array<std::array<double, 3>, 3> hv{};
    for (int a = 0; a < 3; ++a) {
      gv[a] = *testing::central_difference([&](double x, double y, double z) { return value(x, y, z); }, p, a, 1e-3);
      for (int b = 0; b < 3; ++b) {
        ir::Interpreter ga(ir::Tape(g, std::vector<ir::NodeId>{grad[a]}));
        hv[a][b] = *testing::central_difference([&](double x, double y, double z) { return ga(x, y, z); }, p, b, 1e-3);
      }
    }
    // Expand the 4x4 bordered determinant along its last row and column.
    double bordered = 0;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        std::array<std::array<double, 3>, 3> m = hv;
        for (int r = 0; r < 3; ++r) m[r][b] = (r == a) ? 1.0 : 0.0;  // cofactor of H[a][b]
        bordered += gv[a] * gv[b] * det3(m);
      }
    }
    const double norm2 = gv[0] * gv[0] + gv[1] * gv[1] + gv[2] * gv[2];
    CHECK(ir::evaluate(g, k, p[0], p[1], p[2]) == doctest::Approx(bordered / (norm2 * norm2)).epsilon(1e-5));
  }
}

TEST_CASE("curvature surfaces and their iterate: level sets of a sphere are spheres") {
  // For f = |p|^2 - 1 every level set through p is a sphere of radius |p|, so
  // K(f)(p) = 1/|p|^2; the curvature surface K - k has the same level sets,
  // so its own curvature surface is again 1/|p|^2 - k2.
  ir::Graph g;
  ir::Differentiator d(g);
  const ir::NodeId f = sphere(g, 1.0);
  const ir::NodeId once = ir::curvature_surface(d, f, ir::Curvature::Gauss, 0.25);
  const ir::NodeId twice = ir::curvature_surface(d, once, ir::Curvature::Gauss, 0.5);
  std::mt19937 rng(34);
  std::uniform_real_distribution<double> t(-2, 2);
  for (int i = 0; i < 50; ++i) {
    const double x = t(rng), y = t(rng), z = t(rng), r2 = x * x + y * y + z * z;
    CHECK(ir::evaluate(g, once, x, y, z) == doctest::Approx(1 / r2 - 0.25).epsilon(1e-10));
    CHECK(ir::evaluate(g, twice, x, y, z) == doctest::Approx(1 / r2 - 0.5).epsilon(1e-8));
  }
  // on the curvature surface itself, |p| = 2
  CHECK(ir::evaluate(g, once, 2, 0, 0) == doctest::Approx(0).scale(1));
}
