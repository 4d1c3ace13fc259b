// The grammar of the formula language, checked node for node against the IR
// built directly.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "isocloud/ir/interpreter.h"
#include "isocloud/parser/parser.h"

using namespace isocloud;

namespace {

struct Fixture {
  ir::Graph g;
  ir::NodeId x = g.x(), y = g.y(), z = g.z();
  ir::NodeId c(double v) { return g.constant(v); }
  ir::NodeId parse(const std::string& text, const parser::Environment& env = {}) {
    return parser::parse_formula(g, parser::make_source("formula", text), env);
  }
};

}  // namespace

TEST_CASE_FIXTURE(Fixture, "numbers, variables and constants") {
  CHECK(parse("2") == c(2));
  CHECK(parse(".5") == c(0.5));
  CHECK(parse("1e-3") == c(1e-3));
  CHECK(parse("2.5E+2") == c(250));
  CHECK(parse("x") == x);
  CHECK(parse("pi") == c(std::numbers::pi));
  CHECK(parse("e") == c(std::numbers::e));
  CHECK(parse("2e") == c(2 * std::numbers::e));  // no digits after e: the constant
}

TEST_CASE_FIXTURE(Fixture, "precedence and associativity") {
  CHECK(parse("x + y*z") == g.add(x, g.mul(y, z)));
  CHECK(parse("x - y - z") == g.sub(g.sub(x, y), z));
  CHECK(parse("x / y / z") == g.div(g.div(x, y), z));
  CHECK(parse("x^y^z") == g.pow(x, g.pow(y, z)));
  CHECK(parse("2^3^2") == c(512));
  CHECK(parse("-x^2") == g.neg(g.pow_int(x, 2)));
  CHECK(parse("x^-2") == g.pow_int(x, -2));
  CHECK(parse("(x + y)^2") == g.pow_int(g.add(x, y), 2));
  CHECK(parse("+x") == x);
  CHECK(parse("x*-y") == g.neg(g.mul(x, y)));
}

TEST_CASE_FIXTURE(Fixture, "juxtaposition multiplies") {
  CHECK(parse("4x^2 y") == g.mul(g.mul(c(4), g.pow_int(x, 2)), y));
  CHECK(parse("2(x+1)") == g.mul(c(2), g.add(x, c(1))));
  CHECK(parse("x y z") == g.mul(g.mul(x, y), z));
  CHECK(parse("(x+1)(x-1)") == g.mul(g.add(x, c(1)), g.sub(x, c(1))));
  CHECK(parse("2 sqrt(x)") == g.mul(c(2), g.apply(ir::Op::Sqrt, x)));
  CHECK(parse("x^2y") == g.mul(g.pow_int(x, 2), y));
}

TEST_CASE_FIXTURE(Fixture, "an equation is its difference") {
  CHECK(parse("x^2 + y^2 = z^2") == g.sub(g.add(g.pow_int(x, 2), g.pow_int(y, 2)), g.pow_int(z, 2)));
}

TEST_CASE_FIXTURE(Fixture, "functions") {
  CHECK(parse("sqrt(x)") == g.apply(ir::Op::Sqrt, x));
  CHECK(parse("atan2(y, x)") == g.apply(ir::Op::Atan2, y, x));
  CHECK(parse("pow(x, 3)") == g.pow_int(x, 3));
  CHECK(parse("min(x, y, z)") == g.apply(ir::Op::Min, g.apply(ir::Op::Min, x, y), z));
  CHECK(parse("T(14, x)") == g.chebyshev(14, x));
  CHECK(parse("T(2 + 1, x)") == g.chebyshev(3, x));
  CHECK(parse("T(0, x)") == c(1));
  for (const char* f : {"abs", "sign", "exp", "log", "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh",
                        "tanh"}) {
    const ir::NodeId n = parse(std::string(f) + "(x)");
    CHECK(ir::op_info(g.node(n).op).name == f);
  }
}

TEST_CASE_FIXTURE(Fixture, "curvature functions") {
  const ir::NodeId k = parse("gauss(x^2 + y^2 + z^2 - 4)");
  CHECK(ir::evaluate(g, k, 0, 2, 0) == doctest::Approx(0.25));
  const ir::NodeId h = parse("mean(x^2 + y^2 + z^2 - 4)");
  CHECK(ir::evaluate(g, h, 0, 0, 2) == doctest::Approx(0.5));
}

TEST_CASE_FIXTURE(Fixture, "definitions, comments and parameters") {
  const ir::NodeId f = parse(
      "# a sphere\n"
      "let r2 = x^2 + y^2 + z^2;  // squared radius\n"
      "let s = r2 - a;\n"
      "s^2 + s;",
      parser::Environment{{{"a", 4.0}}});
  const ir::NodeId s = g.sub(g.add(g.add(g.pow_int(x, 2), g.pow_int(y, 2)), g.pow_int(z, 2)), c(4));
  CHECK(f == g.add(g.pow_int(s, 2), s));
}

TEST_CASE("constant expressions") {
  const auto source = parser::make_source("-D", "sqrt(3)/2 + a");
  CHECK(parser::parse_constant(source, 0, source->text.size(), parser::Environment{{{"a", 1.0}}}) ==
        doctest::Approx(std::sqrt(3) / 2 + 1));
}
