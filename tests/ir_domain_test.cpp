// The simplifier never widens a domain: a simplified node is undefined (NaN)
// exactly where the expression as written is, with the interpreter as the
// judge of the simplified node and direct evaluation of the written form as
// the reference.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "isocloud/ir/interpreter.h"
#include "isocloud/ir/printer.h"
#include "support/random_expressions.h"

using namespace isocloud;
using ir::Op;

namespace {

// Random points of [-3, 3]^3 (fixed seed), and points on the planes where
// the operands below have poles or domain edges (coordinates 0, 1 and -1).
std::vector<std::array<double, 3>> sample_points() {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> coordinate(-3, 3);
  std::vector<std::array<double, 3>> points;
  for (int i = 0; i < 300; ++i) points.push_back({coordinate(rng), coordinate(rng), coordinate(rng)});
  for (double special : {0.0, 1.0, -1.0}) {
    for (int i = 0; i < 20; ++i) points.push_back({special, coordinate(rng), coordinate(rng)});
  }
  return points;
}

// Undefined where t is: t is NaN or infinite (a pole is not a value).
double where_defined(double t, double value) { return std::isfinite(t) ? value : NAN; }

using Reference = std::function<double(double x)>;

// Checks that `node` is NaN at exactly the sample points where `reference`
// (the written form, in x) is, and equal to it elsewhere. Returns the number
// of points where both are NaN, so that a caller can check the test reaches
// the operand's domain edge.
int check_domain(const ir::Graph& g, ir::NodeId node, const Reference& reference) {
  int undefined = 0;
  for (const auto& p : sample_points()) {
    const double expected = reference(p[0]);
    const double got = ir::evaluate(g, node, p[0], p[1], p[2]);
    CAPTURE(p[0]);
    CAPTURE(ir::to_formula(g, node));
    CHECK(std::isnan(got) == std::isnan(expected));
    if (!std::isnan(expected)) CHECK(got == doctest::Approx(expected));
    if (std::isnan(expected) && std::isnan(got)) ++undefined;
  }
  return undefined;
}

}  // namespace

TEST_CASE("totality is known for every node, from its operations") {
  ir::Graph g;
  const ir::NodeId x = g.x(), y = g.y();
  for (ir::NodeId total :
       {x, g.constant(2), g.add(g.mul(x, y), g.apply(Op::Sin, y)), g.apply(Op::Exp, g.neg(x)),
        g.pow_int(g.sub(x, y), 3), g.apply(Op::Min, g.apply(Op::Abs, x), g.apply(Op::Cos, y)),
        g.chebyshev(5, x), g.apply(Op::Atan2, y, x), g.pow(g.constant(2), x), g.apply(Op::Tanh, x)}) {
    CAPTURE(ir::to_formula(g, total));
    CHECK(g.is_total(total));
  }
  for (ir::NodeId partial :
       {g.div(g.constant(1), x), g.apply(Op::Sqrt, x), g.apply(Op::Log, x), g.apply(Op::Tan, x),
        g.apply(Op::Asin, x), g.apply(Op::Acos, x), g.pow_int(x, -1), g.pow(x, g.constant(1.5)),
        g.pow(g.constant(-2), x), g.add(g.apply(Op::Sin, g.apply(Op::Log, x)), y), g.div(x, g.constant(0))}) {
    CAPTURE(ir::to_formula(g, partial));
    CHECK_FALSE(g.is_total(partial));
  }
}

TEST_CASE("0*t, 0/t and -(0*t) keep the domain of a partial t") {
  ir::Graph g;
  const ir::NodeId zero = g.constant(0);
  const ir::NodeId log_x = g.apply(Op::Log, g.x());
  CHECK(check_domain(g, g.mul(zero, log_x), [](double x) { return 0 * std::log(x); }) > 100);
  CHECK(check_domain(g, g.mul(log_x, zero), [](double x) { return std::log(x) * 0; }) > 100);
  CHECK(check_domain(g, g.div(zero, log_x), [](double x) { return 0 / std::log(x); }) > 100);
  CHECK(check_domain(g, g.div(zero, g.x()), [](double x) { return 0 / x; }) == 20);  // the plane x = 0
  CHECK(check_domain(g, g.neg(g.mul(zero, log_x)), [](double x) { return -(0 * std::log(x)); }) > 100);
  CHECK(check_domain(g, g.mul(zero, g.neg(log_x)), [](double x) { return 0 * -std::log(x); }) > 100);
  // -0 is 0, so these are one node
  CHECK(g.neg(g.mul(zero, log_x)) == g.mul(zero, log_x));
  CHECK(g.mul(zero, g.neg(log_x)) == g.mul(zero, log_x));
  // a total t still folds
  CHECK(g.mul(zero, g.apply(Op::Exp, g.x())) == zero);
}

TEST_CASE("t^0 and T_0(t) are 1 only where a partial t is defined") {
  ir::Graph g;
  const ir::NodeId log_x = g.apply(Op::Log, g.x());
  const ir::NodeId sqrt_x = g.apply(Op::Sqrt, g.x());
  const auto one_where_log = [](double x) { return where_defined(std::log(x), 1.0); };
  CHECK(check_domain(g, g.pow_int(log_x, 0), one_where_log) > 100);
  CHECK(check_domain(g, g.pow(log_x, g.constant(0)), one_where_log) > 100);
  CHECK(check_domain(g, g.chebyshev(0, sqrt_x), [](double x) { return where_defined(std::sqrt(x), 1.0); }) > 100);
  CHECK(check_domain(g, g.pow_int(g.pow_int(g.x(), -2), 0), [](double x) { return where_defined(1 / (x * x), 1.0); }) ==
        20);
  CHECK(g.pow_int(g.apply(Op::Sin, g.x()), 0) == g.constant(1));  // a total t still folds
  CHECK(g.chebyshev(0, g.x()) == g.constant(1));
}

TEST_CASE("(t^m)^n merges unless both powers are negative") {
  ir::Graph g;
  const ir::NodeId x = g.x();
  // (x^-1)^-1 is undefined at 0 (a pole inside), x is not
  CHECK(g.pow_int(g.pow_int(x, -1), -1) != x);
  CHECK(g.node(g.pow_int(g.pow_int(x, -1), -1)).a == g.pow_int(x, -1));
  CHECK(g.pow_int(g.pow_int(x, -1), 2) == g.pow_int(x, -2));
  CHECK(g.pow_int(g.pow_int(x, 2), -3) == g.pow_int(x, -6));
  CHECK(g.pow_int(g.pow_int(x, 2), 3) == g.pow_int(x, 6));
}

TEST_CASE("property: random expressions are undefined exactly where their written form is") {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> coordinate(-2, 2);
  int undefined = 0, compared = 0;
  for (int i = 0; i < 3000; ++i) {
    ir::Graph g;
    const testing::RandomTree tree = testing::random_tree(rng, {.max_depth = 4, .functions = true});
    ir::Interpreter interpreter(ir::Tape(g, std::vector<ir::NodeId>{testing::to_graph(tree, g)}));
    for (int k = 0; k < 4; ++k) {
      std::array<double, 3> p = {coordinate(rng), coordinate(rng), coordinate(rng)};
      if (k == 0) p[static_cast<std::size_t>(i % 3)] = 0;  // where divisions and logs have their poles
      if (testing::overflows_tree(tree, p)) continue;      // 0*inf is NaN even where inf is an overflow
      const bool expected = std::isnan(testing::evaluate_tree(tree, p));
      const bool got = std::isnan(interpreter(p[0], p[1], p[2]));
      if (got != expected)
        FAIL_CHECK((got ? "NaN, expected a value" : "a value, expected NaN")
                   << " at " << p[0] << ", " << p[1] << ", " << p[2] << ": " << ir::to_formula(g, testing::to_graph(tree, g)));
      undefined += expected;
      ++compared;
    }
  }
  CHECK(compared > 9000);
  CHECK(undefined > 1000);
}
