// Symbolic derivatives against finite differences of the interpreter.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "isocloud/ir/derivative.h"
#include "isocloud/ir/interpreter.h"
#include "isocloud/ir/printer.h"
#include "isocloud/ir/tape.h"
#include "support/finite_difference.h"
#include "support/random_expressions.h"

using namespace isocloud;

namespace {

testing::ScalarField field(const ir::Graph& g, ir::NodeId f) {
  auto interpreter = std::make_shared<ir::Interpreter>(ir::Tape(g, std::vector<ir::NodeId>{f}));
  return [interpreter](double x, double y, double z) { return (*interpreter)(x, y, z); };
}

}  // namespace

TEST_CASE("derivatives of the basic rules") {
  ir::Graph g;
  const ir::NodeId x = g.x(), y = g.y();
  CHECK(ir::derivative(g, g.pow_int(x, 3), ir::Var::X) == g.mul(g.constant(3), g.pow_int(x, 2)));
  CHECK(ir::derivative(g, g.mul(x, y), ir::Var::X) == y);
  CHECK(ir::derivative(g, g.mul(x, y), ir::Var::Z) == g.constant(0));
  CHECK(ir::derivative(g, g.apply(ir::Op::Sin, x), ir::Var::X) == g.apply(ir::Op::Cos, x));
  // T_3' = 12x^2 - 3, expressed through T_2: 6 T_2(x) + 3
  const ir::NodeId d3 = ir::derivative(g, g.chebyshev(3, x), ir::Var::X);
  CHECK(ir::evaluate(g, d3, 0.3, 0, 0) == doctest::Approx(12 * 0.09 - 3));
}

TEST_CASE("a term that does not depend on the variable has the structural zero derivative, even where partial") {
  ir::Graph g;
  const ir::NodeId x = g.x(), y = g.y(), z = g.z();
  const ir::NodeId log_y = g.apply(ir::Op::Log, y);
  const ir::NodeId zero = g.constant(0);
  // no 0/y, 0*(1/y) or 0*log(y) is built: the Graph would keep them
  for (ir::NodeId partial : {log_y, g.div(z, y), g.apply(ir::Op::Asin, y), g.pow(y, z), g.apply(ir::Op::Sqrt, y)})
    CHECK(ir::derivative(g, partial, ir::Var::X) == zero);
  CHECK(ir::derivative(g, g.add(log_y, g.pow_int(x, 2)), ir::Var::X) == g.mul(g.constant(2), x));
  CHECK(ir::derivative(g, g.mul(x, log_y), ir::Var::X) == log_y);
  CHECK(ir::derivative(g, g.div(x, log_y), ir::Var::X) == g.div(log_y, g.pow_int(log_y, 2)));
  CHECK(ir::derivative(g, g.apply(ir::Op::Atan2, x, log_y), ir::Var::X) ==
        g.div(log_y, g.add(g.pow_int(x, 2), g.pow_int(log_y, 2))));
  CHECK(ir::derivative(g, g.pow(log_y, x), ir::Var::X) == g.mul(g.pow(log_y, x), g.apply(ir::Op::Log, log_y)));
  const ir::Hessian h = ir::hessian(g, g.add(log_y, g.apply(ir::Op::Sqrt, x)));
  CHECK(h[0][1] == zero);
  CHECK(h[0][2] == zero);
  CHECK(h[1][2] == zero);
  // where f is defined (y > 0), 0*log(y) has derivative 0
  CHECK(ir::derivative(g, g.mul(zero, log_y), ir::Var::Y) == zero);
}

TEST_CASE("derivatives share subexpressions with the function") {
  ir::Graph g;
  const ir::NodeId r2 = g.add(g.add(g.pow_int(g.x(), 2), g.pow_int(g.y(), 2)), g.pow_int(g.z(), 2));
  const ir::NodeId f = g.apply(ir::Op::Sqrt, r2);
  const ir::Gradient grad = ir::gradient(g, f);
  // d sqrt(r2)/dx = 2x / (2 sqrt(r2)): the sqrt node itself is reused
  const auto nodes = ir::reachable(g, std::vector<ir::NodeId>{grad[0]});
  CHECK(std::find(nodes.begin(), nodes.end(), f) != nodes.end());
}

TEST_CASE("property: gradients of random expressions match finite differences wherever they are smooth") {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> coordinate(-1.5, 1.5);
  int compared = 0;
  for (int i = 0; i < 600; ++i) {
    ir::Graph g;
    const ir::NodeId f = testing::random_expression(g, rng, {.max_depth = 4, .functions = true});
    ir::Differentiator d(g);
    const ir::Gradient grad = d.gradient(f);
    const auto numeric = field(g, f);
    const std::vector<ir::NodeId> parts = ir::reachable(g, std::vector<ir::NodeId>{f});
    ir::Interpreter subexpressions(ir::Tape(g, parts));
    std::vector<double> values(parts.size());
    for (int k = 0; k < 3; ++k) {
      const std::array<double, 3> p = {coordinate(rng), coordinate(rng), coordinate(rng)};
      // The chain rule needs every subexpression finite (exp(1e4) may vanish inside a max).
      subexpressions.evaluate(p[0], p[1], p[2], values);
      if (!std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); })) continue;
      for (int axis = 0; axis < 3; ++axis) {
        const auto expected = testing::central_difference(numeric, p, axis, 1e-3);
        if (!expected || std::fabs(*expected) > 1e8) continue;
        const double got = ir::evaluate(g, grad[axis], p[0], p[1], p[2]);
        if (!(std::fabs(got - *expected) <= 1e-6 * (1.0 + std::fabs(*expected))))
          FAIL_CHECK("d/d" << "xyz"[axis] << " of " << ir::to_formula(g, f, " ") << " at " << p[0] << "," << p[1] << ","
                            << p[2] << ": " << got << ", finite difference " << *expected);
        ++compared;
      }
    }
  }
  CHECK(compared > 4000);
}

TEST_CASE("the Hessian is symmetric and matches differences of the gradient") {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> coordinate(-1.5, 1.5);
  int compared = 0;
  for (int i = 0; i < 200; ++i) {
    ir::Graph g;
    const ir::NodeId f = testing::random_expression(g, rng, {.max_depth = 4, .functions = false});
    ir::Differentiator d(g);
    const ir::Gradient grad = d.gradient(f);
    const ir::Hessian h = d.hessian(f);
    const std::array<double, 3> p = {coordinate(rng), coordinate(rng), coordinate(rng)};
    for (int i2 = 0; i2 < 3; ++i2) {
      for (int j = 0; j < 3; ++j) {
        CHECK(h[i2][j] == h[j][i2]);
        const auto expected = testing::central_difference(field(g, grad[i2]), p, j, 1e-3);
        if (!expected) continue;
        CHECK(ir::evaluate(g, h[i2][j], p[0], p[1], p[2]) ==
              doctest::Approx(*expected).epsilon(1e-6).scale(1.0));
        ++compared;
      }
    }
  }
  CHECK(compared > 1500);
}
