// The division-free form the engine plots: the same sign as f wherever f is
// defined, no division left where the denominators are non-negative.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "isocloud/ir/curvature.h"
#include "isocloud/ir/interpreter.h"
#include "isocloud/ir/sign_form.h"

using namespace isocloud;

namespace {

ir::NodeId torus(ir::Graph& g) {
  const ir::NodeId r2 = g.add(g.add(g.pow_int(g.x(), 2), g.pow_int(g.y(), 2)), g.pow_int(g.z(), 2));
  const ir::NodeId rho2 = g.add(g.pow_int(g.x(), 2), g.pow_int(g.y(), 2));
  return g.sub(g.pow_int(g.add(r2, g.constant(0.84)), 2), g.mul(g.constant(4.0), rho2));
}

bool has_division(const ir::Graph& g, ir::NodeId id) {
  const ir::Node& n = g.node(id);
  if (n.op == ir::Op::Div) return true;
  const int a = ir::arity(n.op);
  return (a >= 1 && has_division(g, n.a)) || (a == 2 && has_division(g, n.b));
}

// f and its sign form agree in sign at random points where f is finite and
// not within rounding of zero.
void check_same_sign(ir::Graph& g, ir::NodeId f, ir::NodeId s) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-2, 2);
  int compared = 0;
  for (int k = 0; k < 2000; ++k) {
    const double x = coordinate(rng), y = coordinate(rng), z = coordinate(rng);
    const double fv = ir::evaluate(g, f, x, y, z), sv = ir::evaluate(g, s, x, y, z);
    if (!std::isfinite(fv) || std::abs(fv) < 1e-9) continue;
    ++compared;
    CHECK((fv > 0) == (sv > 0));
  }
  CHECK(compared > 1500);
}

}  // namespace

TEST_CASE("a curvature surface K = k loses its division and keeps its sign") {
  ir::Graph g;
  ir::Differentiator d(g);
  for (const double k : {-1.0, 0.0, 0.5}) {
    const ir::NodeId f = g.sub(ir::gaussian_curvature(d, torus(g)), g.constant(k));
    const ir::NodeId s = ir::sign_form(g, f);
    CHECK(has_division(g, f));
    CHECK_FALSE(has_division(g, s));
    check_same_sign(g, f, s);
  }
  const ir::NodeId mean = g.add(ir::mean_curvature(d, torus(g)), g.constant(0.3));
  check_same_sign(g, mean, ir::sign_form(g, mean));
}

TEST_CASE("a division by what may be negative, and a formula without division, are kept") {
  ir::Graph g;
  const ir::NodeId by_x = g.sub(g.div(g.y(), g.x()), g.constant(1));
  CHECK(ir::sign_form(g, by_x) == by_x);
  const ir::NodeId t = torus(g);
  CHECK(ir::sign_form(g, t) == t);
  // 1 / (x^2 + 1) - 1/2 has the sign of 1 - (x^2 + 1) / 2.
  const ir::NodeId bump = g.sub(g.div(g.constant(1), g.add(g.pow_int(g.x(), 2), g.constant(1))), g.constant(0.5));
  const ir::NodeId s = ir::sign_form(g, bump);
  CHECK_FALSE(has_division(g, s));
  check_same_sign(g, bump, s);
}

TEST_CASE("a division by zero is not cleared: f undefined everywhere stays so") {
  ir::Graph g;
  for (const ir::NodeId f : {g.div(g.constant(0), g.constant(0)), g.add(g.div(g.constant(0), g.constant(0)), g.x()),
                             g.sub(g.div(g.y(), g.constant(0)), g.constant(1)),
                             g.div(g.x(), g.mul(g.constant(0), g.apply(ir::Op::Sqrt, g.y())))}) {
    const ir::NodeId s = ir::sign_form(g, f);
    CHECK(std::isnan(ir::evaluate(g, s, 0.25, 0.5, -0.5)) == std::isnan(ir::evaluate(g, f, 0.25, 0.5, -0.5)));
    CHECK(has_division(g, s));
  }
}
