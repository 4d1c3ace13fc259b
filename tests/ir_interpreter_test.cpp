// The reference interpreter and the scalar meaning of each operation.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "isocloud/ir/interpreter.h"
#include "isocloud/ir/scalar.h"

using namespace isocloud;

TEST_CASE("Chebyshev polynomials agree with cos(n acos x) on [-1, 1] and grow outside") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> t(-1, 1);
  for (int n = 0; n <= 20; ++n) {
    for (int k = 0; k < 50; ++k) {
      const double x = t(rng);
      CHECK(ir::chebyshev(n, x) == doctest::Approx(std::cos(n * std::acos(x))).epsilon(1e-11));
    }
    CHECK(ir::chebyshev(n, 1.0) == 1.0);
  }
  CHECK(ir::chebyshev(8, 1.1) == doctest::Approx(std::cosh(8 * std::acosh(1.1))));
  CHECK(ir::chebyshev(14, 0.5) == doctest::Approx(std::cos(14 * std::acos(0.5))));
}

TEST_CASE("integer powers by squaring, negative exponents as reciprocals") {
  CHECK(ir::pow_int(3, 0) == 1);
  CHECK(ir::pow_int(-2, 3) == -8);
  CHECK(ir::pow_int(2, -2) == 0.25);
  CHECK(ir::pow_int(1.5, 7) == doctest::Approx(std::pow(1.5, 7)));
  CHECK(std::isinf(ir::pow_int(0, -1)));
}

TEST_CASE("the interpreter evaluates several roots of one tape") {
  ir::Graph g;
  const ir::NodeId r2 = g.add(g.add(g.pow_int(g.x(), 2), g.pow_int(g.y(), 2)), g.pow_int(g.z(), 2));
  const ir::NodeId s = g.apply(ir::Op::Sqrt, r2);
  const ir::NodeId a = g.apply(ir::Op::Atan2, g.y(), g.x());
  ir::Interpreter interpreter(ir::Tape(g, std::vector<ir::NodeId>{s, r2, a}));
  double out[3];
  interpreter.evaluate(1, 2, 2, out);
  CHECK(out[0] == 3);
  CHECK(out[1] == 9);
  CHECK(out[2] == doctest::Approx(std::atan2(2.0, 1.0)));
}

TEST_CASE("sign, min and max, min and max are undefined where an operand is") {
  CHECK(ir::apply(ir::Op::Sign, -0.5, 0, 0) == -1);
  CHECK(ir::apply(ir::Op::Sign, 0.0, 0, 0) == 0);
  CHECK(std::isnan(ir::apply(ir::Op::Sign, NAN, 0, 0)));
  CHECK(ir::apply(ir::Op::Min, 2, -1, 0) == -1);
  CHECK(ir::apply(ir::Op::Max, 2, -1, 0) == 2);
  CHECK(std::isnan(ir::apply(ir::Op::Max, NAN, 1, 0)));
  CHECK(std::isnan(ir::apply(ir::Op::Min, 1, NAN, 0)));
  CHECK(ir::apply(ir::Op::Atan2, 1, -1, 0) == doctest::Approx(3 * std::numbers::pi / 4));
}
