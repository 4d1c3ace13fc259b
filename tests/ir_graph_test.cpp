// The hash-consed DAG and its simplifying constructors.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "isocloud/ir/graph.h"
#include "isocloud/ir/interpreter.h"
#include "isocloud/ir/tape.h"
#include "support/random_expressions.h"

using namespace isocloud;
using ir::Op;

TEST_CASE("structurally equal subexpressions are one node") {
  ir::Graph g;
  const auto x2 = [&] { return g.pow_int(g.x(), 2); };
  const ir::NodeId a = g.add(x2(), g.mul(g.constant(3), x2()));
  const ir::NodeId b = g.add(x2(), g.mul(g.constant(3), x2()));
  CHECK(a == b);
  CHECK(x2() == x2());
  const std::size_t before = g.size();
  (void)g.add(x2(), g.mul(g.constant(3), x2()));
  CHECK(g.size() == before);
}

TEST_CASE("commutative operations share one node for either operand order") {
  ir::Graph g;
  CHECK(g.add(g.x(), g.y()) == g.add(g.y(), g.x()));
  CHECK(g.mul(g.x(), g.z()) == g.mul(g.z(), g.x()));
  CHECK(g.apply(Op::Min, g.x(), g.y()) == g.apply(Op::Min, g.y(), g.x()));
  CHECK(g.sub(g.x(), g.y()) != g.sub(g.y(), g.x()));
}

TEST_CASE("identities and constant folding") {
  ir::Graph g;
  const ir::NodeId x = g.x();
  const ir::NodeId zero = g.constant(0), one = g.constant(1);
  CHECK(g.mul(zero, x) == zero);
  CHECK(g.mul(x, one) == x);
  CHECK(g.add(x, zero) == x);
  CHECK(g.sub(x, zero) == x);
  CHECK(g.pow_int(x, 1) == x);
  CHECK(g.pow_int(x, 0) == one);
  CHECK(g.pow(x, g.constant(1)) == x);
  CHECK(g.div(x, one) == x);
  CHECK(g.neg(g.neg(x)) == x);
  CHECK(g.add(g.constant(2), g.constant(3)) == g.constant(5));
  CHECK(g.apply(Op::Sqrt, g.constant(4)) == g.constant(2));
  CHECK(g.chebyshev(3, g.constant(0.5)) == g.constant(-1));
  // constants merge through sums and products
  CHECK(g.add(g.constant(2), g.add(g.constant(3), x)) == g.add(g.constant(5), x));
  CHECK(g.mul(g.constant(2), g.mul(g.constant(3), x)) == g.mul(g.constant(6), x));
  CHECK(g.sub(g.add(x, g.constant(5)), g.constant(2)) == g.add(x, g.constant(3)));
}

TEST_CASE("folding that would give infinity or NaN is left to evaluation") {
  ir::Graph g;
  const ir::NodeId q = g.div(g.constant(1), g.constant(0));
  CHECK(g.node(q).op == Op::Div);
  CHECK(g.node(g.apply(Op::Log, g.constant(-1))).op == Op::Log);
  CHECK(std::isinf(ir::evaluate(g, q, 0, 0, 0)));
}

TEST_CASE("integer powers stay integer powers") {
  ir::Graph g;
  CHECK(g.node(g.pow(g.x(), g.constant(2))).op == Op::PowInt);
  CHECK(g.node(g.pow(g.x(), g.constant(-3))).n == -3);
  CHECK(g.node(g.pow(g.x(), g.constant(1.5))).op == Op::Pow);
  CHECK(g.pow(g.x(), g.constant(0.5)) == g.apply(Op::Sqrt, g.x()));  // the same value, the same domain
  CHECK(g.mul(g.x(), g.x()) == g.pow_int(g.x(), 2));
  CHECK(g.pow_int(g.pow_int(g.x(), 2), 3) == g.pow_int(g.x(), 6));
  CHECK(g.mul(g.pow_int(g.y(), 2), g.y()) == g.pow_int(g.y(), 3));
  CHECK(g.pow_int(g.neg(g.x()), 2) == g.pow_int(g.x(), 2));
}

TEST_CASE("negation is pulled outward and subtraction kept canonical") {
  ir::Graph g;
  const ir::NodeId x = g.x(), y = g.y();
  CHECK(g.add(x, g.neg(y)) == g.sub(x, y));
  CHECK(g.sub(x, g.neg(y)) == g.add(x, y));
  CHECK(g.mul(g.neg(x), y) == g.neg(g.mul(x, y)));
  CHECK(g.mul(g.constant(-2), x) == g.neg(g.mul(g.constant(2), x)));
  CHECK(g.add(x, g.constant(-1)) == g.sub(x, g.constant(1)));
  CHECK(g.neg(g.sub(x, y)) == g.sub(y, x));
  CHECK(g.chebyshev(3, g.neg(x)) == g.neg(g.chebyshev(3, x)));
  CHECK(g.apply(Op::Abs, g.neg(x)) == g.apply(Op::Abs, x));
}

TEST_CASE("no rewriting of a value's domain: x/x and sqrt(x)^2 are kept") {
  ir::Graph g;
  CHECK(g.node(g.div(g.x(), g.x())).op == Op::Div);
  CHECK(g.node(g.pow_int(g.apply(Op::Sqrt, g.x()), 2)).op == Op::PowInt);
}

TEST_CASE("operands come before their users, so id order is topological") {
  ir::Graph g;
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) (void)testing::random_expression(g, rng);
  for (ir::NodeId id = 0; id < g.size(); ++id) {
    const ir::Node& n = g.node(id);
    if (ir::arity(n.op) >= 1) CHECK(n.a < id);
    if (ir::arity(n.op) >= 2) CHECK(n.b < id);
  }
}

TEST_CASE("property: simplification keeps the value of random polynomials") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coordinate(-2, 2);
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    ir::Graph g;
    const testing::RandomTree tree = testing::random_tree(rng, {.max_depth = 6, .functions = false});
    ir::Interpreter interpreter(ir::Tape(g, std::vector<ir::NodeId>{testing::to_graph(tree, g)}));
    for (int k = 0; k < 4; ++k) {
      const std::array<double, 3> p = {coordinate(rng), coordinate(rng), coordinate(rng)};
      const double expected = testing::evaluate_tree(tree, p);
      const double bound = 1e-13 * (1.0 + testing::magnitude_tree(tree, p));
      const double got = interpreter(p[0], p[1], p[2]);
      if (std::fabs(got - expected) > bound) FAIL_CHECK("got " << got << ", expected " << expected);
      ++checked;
    }
  }
  CHECK(checked == 12000);
}

TEST_CASE("property: simplification keeps the value of random expressions wherever they are defined") {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> coordinate(-2, 2);
  int compared = 0;
  for (int i = 0; i < 3000; ++i) {
    ir::Graph g;
    const testing::RandomTree tree = testing::random_tree(rng, {.max_depth = 4, .functions = true});
    ir::Interpreter interpreter(ir::Tape(g, std::vector<ir::NodeId>{testing::to_graph(tree, g)}));
    for (int k = 0; k < 4; ++k) {
      const std::array<double, 3> p = {coordinate(rng), coordinate(rng), coordinate(rng)};
      const double expected = testing::evaluate_tree(tree, p);
      // defined: every part finite (a pole such as 0^-2 is not a value, and (0^-2)^0 is undefined)
      if (!std::isfinite(expected) || std::fabs(expected) > 1e12 || testing::overflows_tree(tree, p)) continue;
      const double got = interpreter(p[0], p[1], p[2]);
      if (!(std::fabs(got - expected) <= 1e-9 * (1.0 + std::fabs(expected))))
        FAIL_CHECK("got " << got << ", expected " << expected);
      ++compared;
    }
  }
  CHECK(compared > 6000);
}
