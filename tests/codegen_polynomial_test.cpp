// Polynomial subexpressions in Horner form (codegen/scalar_program.h): the
// rewritten point and batch values against a long double oracle of the
// expression as written, within the stated value_tolerance in units of the
// sum of |terms|, on every back end; T_n against cos(n acos x).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "isocloud/codegen/evaluator.h"
#include "isocloud/codegen/scalar_program.h"
#include "support/library.h"

using namespace isocloud;
using codegen::Backend;
using ir::Op;

namespace {

// f at p in long double as written, and the sum of |terms| of f at p: the
// same with every constant and variable replaced by its absolute value and
// every subtraction by an addition (T_n with its coefficients' absolute
// values, from |T_{k+1}| <= 2|a| |T_k| + |T_{k-1}|). Only for polynomials.
struct Oracle {
  long double value, magnitude;
};

Oracle oracle(const ir::Tape& tape, double x, double y, double z) {
  const auto code = tape.instructions();
  std::vector<long double> v(code.size()), m(code.size());
  const long double point[3] = {x, y, z};
  for (std::size_t i = 0; i < code.size(); ++i) {
    const ir::Instruction& in = code[i];
    const long double a = v[in.a], b = v[in.b], ma = m[in.a], mb = m[in.b];
    switch (in.op) {
      case Op::Const: v[i] = in.value, m[i] = std::fabs(in.value); break;
      case Op::Var: v[i] = point[in.n], m[i] = std::fabs(point[in.n]); break;
      case Op::Add: v[i] = a + b, m[i] = ma + mb; break;
      case Op::Sub: v[i] = a - b, m[i] = ma + mb; break;
      case Op::Mul: v[i] = a * b, m[i] = ma * mb; break;
      case Op::Div: v[i] = a / b, m[i] = ma / std::fabs(b); break;
      case Op::Neg: v[i] = -a, m[i] = ma; break;
      case Op::PowInt: v[i] = std::pow(a, in.n), m[i] = std::pow(ma, in.n); break;
      case Op::Cheb: {
        long double t0 = 1, t1 = a, s0 = 1, s1 = ma;
        for (int k = 1; k < in.n; ++k) {
          t0 = std::exchange(t1, 2 * a * t1 - t0);
          s0 = std::exchange(s1, 2 * ma * s1 + s0);
        }
        v[i] = in.n == 0 ? 1 : t1, m[i] = in.n == 0 ? 1 : s1;
        break;
      }
      default: FAIL("not a polynomial operation");
    }
  }
  const std::uint32_t o = tape.outputs()[0];
  return {v[o], m[o]};
}

bool is_polynomial(const ir::Tape& tape) {
  const auto code = tape.instructions();
  return std::all_of(code.begin(), code.end(), [](const ir::Instruction& in) {
    return in.op == Op::Const || in.op == Op::Var || in.op == Op::Add || in.op == Op::Sub || in.op == Op::Mul ||
           in.op == Op::Neg || in.op == Op::Cheb || (in.op == Op::PowInt && in.n >= 0);
  });
}

// How many of n random points in [-spread, spread]^3 the back end's batch
// and point values put further than value_tolerance * |terms| from the oracle.
int outside_tolerance(Backend backend, ir::Graph& g, ir::NodeId f, double spread, std::mt19937& rng, int n) {
  const auto e = codegen::make_evaluator(g, f, {.interval = false, .mean_value = false}, backend);
  const ir::Tape tape(g, std::vector<ir::NodeId>{f});
  std::uniform_real_distribution<double> t(-spread, spread);
  std::vector<double> x(static_cast<std::size_t>(n)), y(x), z(x), out(x);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = t(rng), y[i] = t(rng), z[i] = t(rng);
  e->batch(x.size(), x.data(), y.data(), z.data(), out.data());
  int wrong = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Oracle o = oracle(tape, x[i], y[i], z[i]);
    const long double bound = codegen::value_tolerance * o.magnitude;
    wrong += std::fabs(out[i] - o.value) > bound || std::fabs(e->point(x[i], y[i], z[i]) - o.value) > bound;
  }
  return wrong;
}

// Random polynomials: sums of products of powers, and products, powers and
// T_n of such sums (as the library writes its surfaces).
ir::NodeId random_polynomial(ir::Graph& g, std::mt19937& rng) {
  std::uniform_int_distribution<int> exponent(0, 4), coefficient(-9, 9), shape(0, 3), order(2, 6);
  const auto sum = [&](int terms) {
    ir::NodeId s = g.constant(0);
    for (int k = 0; k < terms; ++k) {
      ir::NodeId term = g.constant(coefficient(rng) / 4.0);
      for (ir::NodeId v : {g.x(), g.y(), g.z()}) term = g.mul(term, g.pow_int(v, exponent(rng)));
      s = g.add(s, term);
    }
    return s;
  };
  switch (shape(rng)) {
    case 0: return sum(12);
    case 1: return g.sub(g.mul(sum(3), sum(4)), sum(2));
    case 2: return g.add(g.pow_int(sum(3), order(rng)), sum(2));
    default: return g.mul(g.chebyshev(order(rng), sum(2)), g.chebyshev(order(rng), g.y()));
  }
}

std::size_t arithmetic(const codegen::ScalarProgram& p) {
  return static_cast<std::size_t>(std::count_if(p.instructions.begin(), p.instructions.end(),
                                                [](const ir::Instruction& in) { return ir::arity(in.op) > 0; }));
}

}  // namespace

TEST_CASE("rewritten random polynomials are within the stated tolerance of the exact value on every back end") {
  ir::Graph g;
  std::mt19937 shapes(3), points(4);
  std::vector<ir::NodeId> cases;
  for (int i = 0; i < 24; ++i) cases.push_back(random_polynomial(g, shapes));
  for (Backend b : codegen::all_backends) {
    for (ir::NodeId f : cases) CHECK(outside_tolerance(b, g, f, 1.5, points, 200) == 0);
  }
}

TEST_CASE("library polynomials are within the stated tolerance of the exact value on every back end") {
  ir::Graph g;
  std::mt19937 rng(5);
  int polynomials = 0;
  for (const std::string& name : testing::source_library().names()) {
    const testing::LoadedSurface s = testing::load_surface(g, name);
    if (!is_polynomial(ir::Tape(g, std::vector<ir::NodeId>{s.root}))) continue;
    ++polynomials;
    const double spread = std::max(std::fabs(s.surface.box.lo[0]), std::fabs(s.surface.box.hi[0]));
    for (Backend b : codegen::all_backends) CHECK_MESSAGE(outside_tolerance(b, g, s.root, spread, rng, 300) == 0, name);
  }
  CHECK(polynomials >= 8);
}

TEST_CASE("T_n is Horner in x^2 up to the stated order, within tolerance of cos(n acos x) and the recurrence") {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> inside(-1, 1), outside(1, 1.5);
  for (int n = 0; n <= 21; ++n) {
    ir::Graph g;
    const ir::NodeId f = g.chebyshev(n, g.x());
    const ir::Tape tape(g, std::vector<ir::NodeId>{f});
    const codegen::ScalarProgram p = codegen::lower_to_scalar(tape);
    // x^2, then one fused multiply-add per coefficient, and x for odd n.
    if (n >= 2 && n <= codegen::max_horner_chebyshev_order)
      CHECK_MESSAGE(arithmetic(p) == static_cast<std::size_t>(1 + (n - 1) / 2 + 1), n);
    std::vector<double> slots(p.instructions.size());
    int wrong = 0;
    for (int i = 0; i < 200; ++i) {
      const double x = i % 2 ? inside(rng) : (i % 4 ? 1 : -1) * outside(rng);
      double v = 0;
      codegen::interpret_scalar(p, x, 0, 0, slots, std::span(&v, 1));
      const Oracle o = oracle(tape, x, 0, 0);
      const long double exact = std::fabs(x) <= 1 ? std::cos(n * std::acos(static_cast<long double>(x))) : o.value;
      wrong += std::fabs(v - exact) > codegen::value_tolerance * o.magnitude;
    }
    CHECK_MESSAGE(wrong == 0, "T_" << n);
  }
}

TEST_CASE("T(8,x) + T(8,y) + T(8,z) is one Horner form with fused multiply-adds") {
  ir::Graph g;
  const ir::NodeId f = g.add(g.add(g.chebyshev(8, g.x()), g.chebyshev(8, g.y())), g.chebyshev(8, g.z()));
  const codegen::ScalarProgram p = codegen::lower_to_scalar(ir::Tape(g, std::vector<ir::NodeId>{f}));
  const auto fused = std::count_if(p.instructions.begin(), p.instructions.end(), codegen::is_fused_multiply_add);
  CHECK(fused == 12);            // four steps in each of x^2, y^2 and z^2, sums folded into the addends
  CHECK(arithmetic(p) == 15);    // and the three squares; the recurrence took 47
}

TEST_CASE("a polynomial whose expanded form is longer keeps the form it is written in") {
  ir::Graph g;
  const ir::NodeId s = g.add(g.add(g.x(), g.y()), g.add(g.z(), g.constant(1)));
  const ir::NodeId f = g.pow_int(s, 12);  // 455 terms expanded, 7 instructions as written
  const codegen::ScalarProgram p = codegen::lower_to_scalar(ir::Tape(g, std::vector<ir::NodeId>{f}));
  CHECK(arithmetic(p) == 7);
  CHECK(std::none_of(p.instructions.begin(), p.instructions.end(), codegen::is_fused_multiply_add));
}
