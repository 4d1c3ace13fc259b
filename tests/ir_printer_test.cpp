// Printing back to the formula language: parse(print(e)) is e itself.
#include <doctest/doctest.h>

#include <random>

#include "isocloud/ir/derivative.h"
#include "isocloud/ir/printer.h"
#include "isocloud/parser/parser.h"
#include "support/random_expressions.h"

using namespace isocloud;

namespace {

ir::NodeId reparse(ir::Graph& g, const std::string& text) {
  return parser::parse_formula(g, parser::make_source("printed", text));
}

}  // namespace

TEST_CASE("printing uses the usual precedence with the fewest parentheses") {
  ir::Graph g;
  const ir::NodeId x = g.x(), y = g.y(), z = g.z();
  CHECK(ir::to_formula(g, g.add(x, g.mul(y, z))) == "x + y*z");
  CHECK(ir::to_formula(g, g.mul(x, g.add(y, z))) == "x*(y + z)");
  CHECK(ir::to_formula(g, g.sub(x, g.sub(y, z))) == "x - (y - z)");
  CHECK(ir::to_formula(g, g.neg(g.pow_int(x, 2))) == "-x^2");
  CHECK(ir::to_formula(g, g.pow_int(x, -2)) == "x^(-2)");
  CHECK(ir::to_formula(g, g.pow(g.add(x, y), g.constant(1.5))) == "(x + y)^1.5");
  CHECK(ir::to_formula(g, g.chebyshev(8, x)) == "T(8, x)");
  CHECK(ir::to_formula(g, g.apply(ir::Op::Atan2, y, x)) == "atan2(y, x)");
  CHECK(ir::to_formula(g, g.constant(1e-5)) == "1e-05");
}

TEST_CASE("negated products whose first factor would swallow the sign keep parentheses") {
  ir::Graph g;
  // found by the fuzzer as -(0/0), which the Graph now builds as 0/0 (-0 is 0)
  const ir::NodeId zero_over_zero = g.neg(g.mul(g.div(g.constant(0), g.constant(0)), g.x()));
  CHECK(ir::to_formula(g, zero_over_zero) == "-(0/0*x)");
  const ir::NodeId difference = g.neg(g.mul(g.sub(g.x(), g.y()), g.z()));
  CHECK(parser::parse_formula(g, parser::make_source("p", ir::to_formula(g, difference))) == difference);
  CHECK(parser::parse_formula(g, parser::make_source("p", ir::to_formula(g, zero_over_zero))) == zero_over_zero);
}

TEST_CASE("a negated quotient of constants that does not fold prints and parses back to itself") {
  ir::Graph g;
  // found by the fuzzer: -(-5/0*z) printed as --5/0*z, which reads back as
  // 5/0*z; -5/0 is now the node -(5/0) is, so both are one node
  const std::string found = "0--\n5/\n0z";
  const ir::NodeId e = reparse(g, found);
  CHECK(reparse(g, ir::to_formula(g, e)) == e);
  CHECK(e == reparse(g, "5/0*z"));
  CHECK(g.div(g.constant(-5), g.constant(0)) == g.neg(g.div(g.constant(5), g.constant(0))));
  CHECK(g.mul(g.constant(-5), g.constant(1e308)) == g.neg(g.mul(g.constant(5), g.constant(1e308))));
  CHECK(g.div(g.constant(6), g.constant(-3)) == g.constant(-2));
  CHECK(g.mul(g.constant(-2), g.constant(-3)) == g.constant(6));
}

TEST_CASE("expressions kept for their domain print and parse back to themselves") {
  ir::Graph g;
  const ir::NodeId log_x = g.apply(ir::Op::Log, g.x());
  for (ir::NodeId e : {g.mul(g.constant(0), log_x), g.div(g.constant(0), log_x), g.pow_int(log_x, 0),
                       g.pow_int(g.pow_int(g.x(), -1), -1)}) {
    const std::string text = ir::to_formula(g, e);
    CAPTURE(text);
    CHECK(reparse(g, text) == e);
  }
  CHECK(ir::to_formula(g, g.pow_int(log_x, 0)) == "0*log(x) + 1");
}

TEST_CASE("shared subexpressions print once as definitions") {
  ir::Graph g;
  const ir::NodeId x2 = g.pow_int(g.x(), 2);
  const ir::NodeId y2 = g.pow_int(g.y(), 2);
  const ir::NodeId z2 = g.pow_int(g.z(), 2);
  const ir::NodeId r2 = g.add(g.add(x2, y2), z2);
  const ir::NodeId cubic = g.mul(g.constant(3), g.pow_int(r2, 2));
  const ir::NodeId f = g.add(cubic, g.apply(ir::Op::Sqrt, r2));
  CHECK(ir::to_formula(g, f) == "let t1 = x^2 + y^2 + z^2;\n3*t1^2 + sqrt(t1)");
  CHECK(ir::to_formula(g, f, " ") == "let t1 = x^2 + y^2 + z^2; 3*t1^2 + sqrt(t1)");
}

TEST_CASE("property: parse(print(e)) is the same node for random expressions") {
  std::mt19937 rng(41);
  ir::Graph g;
  for (int i = 0; i < 3000; ++i) {
    const ir::NodeId e = testing::random_expression(g, rng, {.max_depth = 6, .functions = true});
    const std::string text = ir::to_formula(g, e, i % 2 ? " " : "\n");
    const ir::NodeId back = reparse(g, text);
    if (back != e) FAIL_CHECK("printed as: " << text << "\nreprinted: " << ir::to_formula(g, back));
  }
}

TEST_CASE("property: derivatives print and parse back to themselves") {
  std::mt19937 rng(42);
  ir::Graph g;
  for (int i = 0; i < 300; ++i) {
    const ir::NodeId e = testing::random_expression(g, rng, {.max_depth = 5, .functions = true});
    for (ir::NodeId part : ir::gradient(g, e)) {
      const std::string text = ir::to_formula(g, part);
      if (reparse(g, text) != part) FAIL_CHECK("printed as: " << text << "\nreprinted: " << ir::to_formula(g, reparse(g, text)));
    }
  }
}

TEST_CASE("printed size stays proportional to the DAG, not the expanded tree") {
  // f_{k+1} = f_k * f_k + x doubles the expanded tree at every step.
  ir::Graph g;
  ir::NodeId f = g.add(g.x(), g.y());
  for (int k = 0; k < 40; ++k) f = g.add(g.mul(f, g.apply(ir::Op::Sin, f)), g.x());
  const std::string text = ir::to_formula(g, f);
  CHECK(text.size() < 4000);
  CHECK(reparse(g, text) == f);
}
