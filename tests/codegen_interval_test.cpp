// Soundness of the interval kernels, the mean-value form and affine
// arithmetic: every value the interpreter computes at a point of a box lies
// in the enclosure of the box.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <array>
#include <random>
#include <string>
#include <vector>

#include "isocloud/codegen/affine.h"
#include "isocloud/codegen/compiled.h"
#include "isocloud/codegen/evaluator.h"
#include "isocloud/codegen/kernels.h"
#include "isocloud/ir/interpreter.h"
#include "isocloud/ir/printer.h"
#include "isocloud/ir/tape.h"
#include "isocloud/ir/scalar.h"
#include "support/boxes.h"
#include "support/library.h"
#include "support/random_expressions.h"

using namespace isocloud;

namespace {

using testing::Box;
using testing::encloses;
using testing::points_in;
using testing::random_box;

// f at p as the interpreter computes it, but NaN (undefined) where some
// division divides by zero: that is a pole, where an enclosure need not hold
// the value IEEE arithmetic carries on (tanh(1 / 0) is 1).
double value_where_defined(const ir::Tape& tape, const std::array<double, 3>& p) {
  const auto program = tape.instructions();
  std::vector<double> slot(program.size());
  for (std::size_t i = 0; i < program.size(); ++i) {
    const ir::Instruction& in = program[i];
    if (in.op == ir::Op::Var) slot[i] = p[static_cast<std::size_t>(in.n)];
    else if (in.op == ir::Op::Const) slot[i] = in.value;
    else if (in.op == ir::Op::Div && slot[in.b] == 0) return NAN;
    else slot[i] = ir::apply(in.op, slot[in.a], ir::arity(in.op) == 2 ? slot[in.b] : 0.0, in.n);
  }
  return slot[tape.outputs()[0]];
}

// Runs the soundness property for one kind of enclosure; returns the number of checks.
long long check_soundness(std::uint32_t seed, int expressions, const char* kind,
                          const std::function<std::function<isocloud_interval(const Box&)>(ir::Graph&, ir::NodeId)>& make) {
  std::mt19937 rng(seed);
  long long checks = 0, violations = 0;
  for (int e = 0; e < expressions; ++e) {
    ir::Graph g;
    const ir::NodeId f = testing::random_expression(g, rng, {.max_depth = 5, .functions = e % 3 != 0});
    const auto enclosure = make(g, f);
    const ir::Tape tape(g, std::vector<ir::NodeId>{f});
    ir::Interpreter interpreter(tape);
    for (int b = 0; b < 40; ++b) {
      const Box box = random_box(rng);
      const isocloud_interval r = enclosure(box);
      for (const auto& p : points_in(box, rng, 80)) {
        const double v = value_where_defined(tape, p);
        CHECK((std::isnan(v) || v == interpreter(p[0], p[1], p[2])));  // the walk is the interpreter's
        ++checks;
        if (!encloses(r, v)) {
          if (++violations <= 5)
            FAIL_CHECK(std::string(kind) << ": " << ir::to_formula(g, f, " ") << " = " << v << " at " << p[0] << ","
                                         << p[1] << "," << p[2] << " outside [" << r.lo << ", " << r.hi << "] over ["
                                         << box.side[0].lo << ", " << box.side[0].hi << "] x [" << box.side[1].lo << ", "
                                         << box.side[1].hi << "] x [" << box.side[2].lo << ", " << box.side[2].hi << "]");
        }
      }
    }
  }
  CHECK(violations == 0);
  return checks;
}

}  // namespace

TEST_CASE("interval kernels enclose every sampled value: over a million checks") {
  const long long checks = check_soundness(81, 300, "interval", [](ir::Graph& g, ir::NodeId f) {
    auto compiled = codegen::compile(g, f);
    return [compiled](const Box& b) { return compiled->interval(b.side[0], b.side[1], b.side[2]); };
  });
  CHECK(checks >= 1000000);
}

namespace {

// Both batch kernels on n random boxes against the single-box kernels, to
// the bit, and the 9 results past n left as they were.
void check_batches(const codegen::CompiledExpression& compiled, std::size_t n, std::mt19937& rng) {
  const isocloud_interval untouched = isocloud_iv_make(-7, 7);
  std::vector<isocloud_interval> x, y, z, natural(n + 9, untouched), mean(n + 9, untouched);
  for (std::size_t i = 0; i < n + 9; ++i) {
    const Box b = random_box(rng);
    x.push_back(b.side[0]);
    y.push_back(b.side[1]);
    z.push_back(b.side[2]);
  }
  compiled.kernels().interval_batch()(n, x.data(), y.data(), z.data(), natural.data());
  compiled.kernels().mean_value_batch()(n, x.data(), y.data(), z.data(), mean.data());
  for (std::size_t i = 0; i < n; ++i) {
    const isocloud_interval one = compiled.interval(x[i], y[i], z[i]);
    const isocloud_interval m = compiled.mean_value(x[i], y[i], z[i]);
    CHECK((std::memcmp(&one, &natural[i], sizeof one) == 0));
    CHECK((std::memcmp(&m, &mean[i], sizeof m) == 0));
  }
  for (std::size_t i = n; i < n + 9; ++i) {
    CHECK((std::memcmp(&untouched, &natural[i], sizeof untouched) == 0));
    CHECK((std::memcmp(&untouched, &mean[i], sizeof untouched) == 0));
  }
}

}  // namespace

// Batches of every length up to three blocks of eight and beyond: the
// vectorised kernels run in blocks of eight, the last one padded, and must
// write the n results and nothing past them.
TEST_CASE("the batch interval kernels, vectorised or not, give the single-box results, and write only n of them") {
  std::mt19937 rng(82);
  for (int e = 0; e < 100; ++e) {
    ir::Graph g;
    const ir::NodeId f = testing::random_expression(g, rng);
    codegen::KernelSet set;
    set.vectorized_intervals = e % 2 == 1;
    check_batches(*codegen::compile(g, f, set), e < 50 ? static_cast<std::size_t>(e / 2) : 64, rng);
  }
  // Boy's f is long enough (70 instructions) for the vectorised form to take F(c) from a function of its own.
  ir::Graph g;
  const auto compiled = codegen::compile(g, testing::load_surface(g, "boy").root, {.vectorized_intervals = true});
  for (std::size_t n : {0, 1, 9, 64}) check_batches(*compiled, n, rng);
}

TEST_CASE("T_n of an interval reaching infinity is unbounded there, not the recurrence's NaN passed over") {
  // T_3(-inf) and T_4(1e300) are inf - inf in the recurrence.
  const isocloud_interval below = isocloud_iv_chebyshev(3, isocloud_iv_make(-INFINITY, 0));
  const isocloud_interval huge = isocloud_iv_chebyshev(4, isocloud_iv_make(0.5, 1e300));
  CHECK(below.lo == -INFINITY);
  CHECK(huge.hi == INFINITY);
  CHECK(!isocloud_iv_is_empty(below));
}

TEST_CASE("the mean-value form encloses every sampled value: over a million checks") {
  const long long checks = check_soundness(83, 300, "mean-value form", [](ir::Graph& g, ir::NodeId f) {
    auto compiled = codegen::compile(g, f);
    return [compiled](const Box& b) { return compiled->mean_value(b.side[0], b.side[1], b.side[2]); };
  });
  CHECK(checks >= 1000000);
}

TEST_CASE("property: the mean-value form excludes a zero wherever the natural enclosure does, and lies within it") {
  std::mt19937 rng(85);
  std::size_t excluded = 0;
  for (int expression = 0; expression < 200; ++expression) {
    ir::Graph g;
    const ir::NodeId f = testing::random_expression(g, rng);
    // The interpreter: the conformance suite holds every back end to its results, bit for bit.
    const auto e = codegen::make_evaluator(g, f, {.interval = true, .mean_value = true}, codegen::Backend::Interpreter);
    for (int k = 0; k < 50; ++k) {
      const Box b = random_box(rng);
      const isocloud_interval natural = e->interval(b.side[0], b.side[1], b.side[2]);
      const isocloud_interval form = e->mean_value(b.side[0], b.side[1], b.side[2]);
      const bool natural_excludes = !(natural.lo <= 0 && natural.hi >= 0);
      excluded += natural_excludes;
      if (natural_excludes) CHECK_FALSE((form.lo <= 0 && form.hi >= 0));
      if (!std::isnan(form.lo)) CHECK((form.lo >= natural.lo && form.hi <= natural.hi));
    }
  }
  CHECK(excluded > 1000);
}

TEST_CASE("affine arithmetic encloses every sampled value: over a million checks") {
  const long long checks = check_soundness(84, 300, "affine", [](ir::Graph& g, ir::NodeId f) {
    auto affine = std::make_shared<codegen::AffineEvaluator>(ir::Tape(g, std::vector<ir::NodeId>{f}));
    return [affine](const Box& b) { return (*affine)(b.side[0], b.side[1], b.side[2]); };
  });
  CHECK(checks >= 1000000);
}

TEST_CASE("interval conventions") {
  const auto iv = [](double lo, double hi) { return isocloud_iv_make(lo, hi); };
  const isocloud_interval square = isocloud_iv_pow_int(iv(-1, 2), 2);
  CHECK(square.lo == 0);
  CHECK(square.hi >= 4);
  CHECK(square.hi < 4.000001);
  const isocloud_interval reciprocal = isocloud_iv_div(iv(1, 1), iv(-1, 1));
  CHECK(reciprocal.lo == -INFINITY);
  CHECK(reciprocal.hi == INFINITY);
  const isocloud_interval root = isocloud_iv_sqrt(iv(-1, 4));
  CHECK(root.lo == 0);
  CHECK(root.hi == doctest::Approx(2));
  CHECK(isocloud_iv_is_empty(isocloud_iv_sqrt(iv(-2, -1))));
  CHECK(isocloud_iv_log(iv(-1, 1)).lo == -INFINITY);
  CHECK(isocloud_iv_is_empty(isocloud_iv_add(isocloud_iv_empty(), iv(0, 1))));
  const isocloud_interval product = isocloud_iv_mul(iv(0, 1), iv(0, INFINITY));  // 0 * inf counts as 0
  CHECK(product.lo <= 0);
  CHECK(product.lo > -1e-300);
  CHECK(product.hi == INFINITY);
  const isocloud_interval third = isocloud_iv_div(iv(1, 1), iv(3, 3));
  CHECK(third.lo < 1.0 / 3);  // rounding is outward
  CHECK(third.hi > 1.0 / 3);
  const isocloud_interval t14 = isocloud_iv_chebyshev(14, iv(-0.1, 0.1));
  CHECK(t14.lo == -1);  // T_14 reaches its minimum at cos(7 pi / 14) = 0
  CHECK(t14.hi == doctest::Approx(isocloud_iv_chebyshev_at(14, 0.1)));
  const isocloud_interval t8 = isocloud_iv_chebyshev(8, iv(0.999, 1.001));
  CHECK(t8.lo > 0.9);  // and only the values near T_8(1) = 1 here
}

TEST_CASE("T_n's interval finds its extrema without a library acos: within 2e-12 of acos, and sound at every extremum") {
  double worst = 0;
  for (int i = 0; i <= 200000; ++i) {
    const double x = -1 + i * 1e-5;
    worst = std::max(worst, std::fabs(isocloud_acos_near(x) - std::acos(x)));
  }
  CHECK(worst < 2e-12);
  // Intervals that end a hair before, at and after each extremum cos(k pi / n).
  for (int n : {3, 8, 14, 20}) {
    for (int k = 0; k <= n; ++k) {
      const double at = std::cos(k * 3.141592653589793 / n), extremum = k % 2 == 0 ? 1.0 : -1.0;
      for (double end : {std::max(-1.0, std::nextafter(at, -2.0)), at, std::min(1.0, std::nextafter(at, 2.0))}) {
        for (const isocloud_interval a : {isocloud_iv_make(end, std::min(1.0, end + 1e-3)), isocloud_iv_make(std::max(-1.0, end - 1e-3), end)}) {
          const isocloud_interval t = isocloud_iv_chebyshev(n, a);
          for (double u : {a.lo, a.hi, 0.5 * (a.lo + a.hi)}) {
            // T_n's exact value, which the recurrence may overshoot by ulps near +-1
            const long double exact = std::cos(n * std::acos(static_cast<long double>(u)));
            CHECK(t.lo <= exact);
            CHECK(t.hi >= exact);
          }
          if (a.lo <= at && at <= a.hi) CHECK((extremum > 0 ? t.hi >= 1.0 : t.lo <= -1.0));
        }
      }
    }
  }
}

namespace {

// One operation of x (unary) or of x and y (binary), with its scalar meaning.
struct Operation {
  std::string name;
  std::function<ir::NodeId(ir::Graph&)> build;
  std::function<double(double, double)> value;
  bool binary;
};

std::vector<Operation> every_operation() {
  std::vector<Operation> ops;
  for (ir::Op op : {ir::Op::Neg, ir::Op::Sqrt, ir::Op::Abs, ir::Op::Sign, ir::Op::Exp, ir::Op::Log, ir::Op::Sin,
                    ir::Op::Cos, ir::Op::Tan, ir::Op::Asin, ir::Op::Acos, ir::Op::Atan, ir::Op::Sinh, ir::Op::Cosh,
                    ir::Op::Tanh})
    ops.push_back({std::string(ir::op_info(op).name), [op](ir::Graph& g) { return g.apply(op, g.x()); },
                   [op](double u, double) { return ir::apply(op, u, 0, 0); }, false});
  for (ir::Op op : {ir::Op::Add, ir::Op::Sub, ir::Op::Mul, ir::Op::Div, ir::Op::Pow, ir::Op::Atan2, ir::Op::Min, ir::Op::Max})
    ops.push_back({std::string(ir::op_info(op).name), [op](ir::Graph& g) { return g.apply(op, g.x(), g.y()); },
                   [op](double u, double v) { return ir::apply(op, u, v, 0); }, true});
  for (int n : {2, 3, -1, -2, 7, 40})
    ops.push_back({"^" + std::to_string(n), [n](ir::Graph& g) { return g.pow_int(g.x(), n); },
                   [n](double u, double) { return ir::pow_int(u, n); }, false});
  for (int n : {3, 8, 14})
    ops.push_back({"T" + std::to_string(n), [n](ir::Graph& g) { return g.chebyshev(n, g.x()); },
                   [n](double u, double) { return ir::chebyshev(n, u); }, false});
  return ops;
}

// Division by zero is a pole, where f is not defined (evaluator_ops.h): the
// enclosure need not hold the infinity or NaN that IEEE arithmetic gives there.
bool defined_at(const Operation& op, double v) { return !(op.name == "/" && v == 0); }

}  // namespace

// Bounds at and near overflow (where a bound that rounds past DBL_MAX must
// stay finite, not become an infinity that excludes everything), underflow
// (subnormals, signed zeros) and the exact infinities, for every operation
// and every back end.
TEST_CASE("every interval operation encloses its values on awkward intervals, in every back end") {
  const double max = 1.7976931348623157e308, tiny = 4.9406564584124654e-324;
  const double ends[] = {-INFINITY, -max, -1e300, -710, -4, -1, -0.5, -1e-310, -tiny, -0.0, 0.0, tiny, 1e-310, 0.5, 1,
                         1.5707963267948966, 3, 710, 1e300, max, INFINITY};
  const std::vector<Operation> ops = every_operation();
  std::mt19937 rng(85);
  std::uniform_real_distribution<double> t(0, 1);
  const auto sample = [&](isocloud_interval i) {
    if (std::isfinite(i.hi - i.lo) && t(rng) < 0.7) return std::fmin(i.lo + t(rng) * (i.hi - i.lo), i.hi);
    return t(rng) < 0.5 ? i.lo : i.hi;
  };
  for (codegen::Backend backend : codegen::all_backends) {
    long long checks = 0, violations = 0;
    for (const Operation& op : ops) {
      ir::Graph g;
      const ir::NodeId f = op.build(g);
      const auto e = codegen::make_evaluator(g, f, {}, backend);
      // The JIT skips the empty tests after an operation that cannot be empty of non-empty arguments.
      const bool never_empty = !codegen::may_be_empty_of_nonempty(ir::Tape(g, std::vector<ir::NodeId>{f}).instructions().back());
      for (double a : ends) {
        for (double b : ends) {
          if (!(a <= b)) continue;
          const isocloud_interval x = isocloud_iv_make(a, b);
          for (double c : ends) {
            for (double d : {c, 1.0, 1e300, max}) {
              if (!(c <= d) || (!op.binary && (c != 0 || d != 0))) continue;
              const isocloud_interval y = isocloud_iv_make(c, d);
              const isocloud_interval r = e->interval(x, y, isocloud_iv_const(0));
              if (never_empty && isocloud_iv_is_empty(r) && ++violations <= 5)
                FAIL_CHECK(codegen::backend_name(backend) << ": " << op.name << " over [" << a << ", " << b << "] x ["
                                                          << c << ", " << d << "] is empty");
              // from finite bounds, a lower bound of +inf (an upper one of -inf) is an overflow that excludes everything
              const bool finite = std::isfinite(a) && std::isfinite(b) && std::isfinite(c) && std::isfinite(d);
              if (finite && !isocloud_iv_is_empty(r) && (r.lo == INFINITY || r.hi == -INFINITY) && ++violations <= 5)
                FAIL_CHECK(codegen::backend_name(backend) << ": " << op.name << " over [" << a << ", " << b << "] x ["
                                                          << c << ", " << d << "] gives [" << r.lo << ", " << r.hi << "]");
              for (int k = 0; k < (op.binary ? 3 : 20); ++k) {
                const double u = sample(x), v = sample(y);
                if (!defined_at(op, v)) continue;
                ++checks;
                if (!encloses(r, op.value(u, v)) && ++violations <= 5)
                  FAIL_CHECK(codegen::backend_name(backend) << ": " << op.name << " at " << u << ", " << v << " = "
                                                            << op.value(u, v) << " outside [" << r.lo << ", " << r.hi << "]");
              }
            }
          }
        }
      }
    }
    CHECK(violations == 0);
    CHECK(checks > 200000);
  }
}

TEST_CASE("an overflowing bound stays finite: log(exp(x)) over [999, 1002] still holds 1000.5") {
  ir::Graph g;
  const ir::NodeId f = g.apply(ir::Op::Sub, g.apply(ir::Op::Log, g.apply(ir::Op::Exp, g.x())), g.constant(1000.5));
  for (codegen::Backend backend : codegen::all_backends) {
    const auto e = codegen::make_evaluator(g, f, {.interval = true, .mean_value = true}, backend);
    const isocloud_interval side = isocloud_iv_make(999, 1002);
    const isocloud_interval natural = e->interval(side, side, side), form = e->mean_value(side, side, side);
    CHECK(natural.lo <= 0);
    CHECK(natural.hi >= 0);
    CHECK(form.lo <= 0);
    CHECK(form.hi >= 0);
  }
  const isocloud_interval huge = isocloud_iv_exp(isocloud_iv_make(1000, 1000));
  CHECK(huge.lo == 1.7976931348623157e308);  // the largest double: below e^1000, and finite
  CHECK(huge.hi == INFINITY);
  const isocloud_interval negative = isocloud_iv_mul(isocloud_iv_make(-1e300, -1e300), isocloud_iv_make(1e300, 1e300));
  CHECK(negative.hi == -1.7976931348623157e308);
  CHECK(negative.lo == -INFINITY);
}

TEST_CASE("division: by [0, 0] is empty, by an interval with 0 at one end a half-line") {
  const auto iv = [](double lo, double hi) { return isocloud_iv_make(lo, hi); };
  CHECK(isocloud_iv_is_empty(isocloud_iv_div(iv(0, 0), iv(0, 0))));  // 0/0
  CHECK(isocloud_iv_is_empty(isocloud_iv_div(iv(1, 2), iv(-0.0, 0.0))));
  const isocloud_interval right = isocloud_iv_div(iv(1, 1), iv(0, 2));
  CHECK(right.lo <= 0.5);
  CHECK(right.lo > 0.49);
  CHECK(right.hi == INFINITY);
  const isocloud_interval left = isocloud_iv_div(iv(1, 1), iv(-2, 0));
  CHECK(left.lo == -INFINITY);
  CHECK(left.hi >= -0.5);
  CHECK(left.hi < -0.49);
  const isocloud_interval zero = isocloud_iv_div(iv(0, 0), iv(-1, 1));  // 0 / b = 0 wherever b != 0
  CHECK(zero.lo == 0);
  CHECK(zero.hi == 0);
  const isocloud_interval both = isocloud_iv_div(iv(-1, 1), iv(0, 1));
  CHECK(both.lo == -INFINITY);
  CHECK(both.hi == INFINITY);
}

namespace {

// The forms of a sum, a difference, a product and a power that
// evaluator_ops.h had before it took their bounds with single min and max
// instructions (fmin, fmax, and clamps that compare with the infinity): the
// oracle of the test below.
constexpr double largest = std::numeric_limits<double>::max();
double clamped_below(double d) { return d == INFINITY ? largest : d; }
double clamped_above(double u) { return u == -INFINITY ? -largest : u; }
double widened_down(double r, double ulps) {
  return clamped_below(r - (std::fmin(std::fabs(r) * (ulps * 0x1p-52), largest) + ulps * 0x1p-1074));
}
double widened_up(double r, double ulps) {
  return clamped_above(r + (std::fmin(std::fabs(r) * (ulps * 0x1p-52), largest) + ulps * 0x1p-1074));
}
bool empty(isocloud_interval a) { return std::isnan(a.lo) || std::isnan(a.hi); }

isocloud_interval sum_by_fmin(isocloud_interval a, isocloud_interval b) {
  if (empty(a) || empty(b)) return isocloud_iv_empty();
  const double lo = a.lo + b.lo, hi = a.hi + b.hi;
  return isocloud_iv_make(std::isnan(lo) ? -INFINITY : widened_down(lo, 1), std::isnan(hi) ? INFINITY : widened_up(hi, 1));
}

isocloud_interval product_by_fmin(isocloud_interval a, isocloud_interval b) {
  if (empty(a) || empty(b)) return isocloud_iv_empty();
  const auto bound = [](double u, double v) { return std::isnan(u * v) ? 0.0 : u * v; };
  const double p[4] = {bound(a.lo, b.lo), bound(a.lo, b.hi), bound(a.hi, b.lo), bound(a.hi, b.hi)};
  return isocloud_iv_make(widened_down(std::fmin(std::fmin(p[0], p[1]), std::fmin(p[2], p[3])), 1),
                          widened_up(std::fmax(std::fmax(p[0], p[1]), std::fmax(p[2], p[3])), 1));
}

isocloud_interval power_by_fmin(isocloud_interval a, int n) {
  if (empty(a)) return isocloud_iv_empty();
  const bool even = n % 2 == 0;
  const double lo = even ? (a.lo <= 0 && a.hi >= 0 ? 0.0 : std::fmin(std::fabs(a.lo), std::fabs(a.hi))) : a.lo;
  const double hi = even ? std::fmax(-a.lo, a.hi) : a.hi;
  int products = 0;
  const double plo = isocloud_iv_pow_chain(lo, n, &products), phi = isocloud_iv_pow_chain(hi, n, &products);
  const double low = widened_down(plo, products + 1.0);
  return isocloud_iv_make(even ? std::fmax(low, 0.0) : low, widened_up(phi, products + 1.0));
}

bool same_bits(isocloud_interval a, isocloud_interval b) {
  if (empty(a) || empty(b)) return empty(a) && empty(b);
  return std::memcmp(&a.lo, &b.lo, sizeof(double)) == 0 && std::memcmp(&a.hi, &b.hi, sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("sums, differences, products and powers give the bits of their fmin and fmax forms, on every pair of awkward intervals") {
  const double max = 1.7976931348623157e308, tiny = 4.9406564584124654e-324;
  const double ends[] = {NAN, -INFINITY, -max, -1e300, -1e200, -4, -1, -1e-310, -tiny, -0.0, 0.0, tiny, 1e-310, 0.5, 3,
                         1e200, 1e300, max, INFINITY};
  std::vector<isocloud_interval> intervals;
  for (double a : ends) {
    for (double b : ends) {
      if (a <= b || std::isnan(a) || std::isnan(b)) intervals.push_back(isocloud_iv_make(a, b));
    }
  }
  long long differences = 0;
  for (const isocloud_interval& a : intervals) {
    for (const isocloud_interval& b : intervals) {
      if (!same_bits(isocloud_iv_mul(a, b), product_by_fmin(a, b)) && ++differences <= 5)
        FAIL_CHECK("[" << a.lo << ", " << a.hi << "] * [" << b.lo << ", " << b.hi << "]");
      if (!same_bits(isocloud_iv_add(a, b), sum_by_fmin(a, b)) && ++differences <= 5)
        FAIL_CHECK("[" << a.lo << ", " << a.hi << "] + [" << b.lo << ", " << b.hi << "]");
      if (!same_bits(isocloud_iv_sub(a, b), sum_by_fmin(a, isocloud_iv_neg(b))) && ++differences <= 5)
        FAIL_CHECK("[" << a.lo << ", " << a.hi << "] - [" << b.lo << ", " << b.hi << "]");
    }
    for (int n = 0; n <= 9; ++n) {
      if (!same_bits(isocloud_iv_pow_int(a, n), power_by_fmin(a, n)) && ++differences <= 5)
        FAIL_CHECK("[" << a.lo << ", " << a.hi << "]^" << n);
    }
  }
  for (double r : ends) {
    for (double ulps : {1.0, 3.0, ISOCLOUD_IV_LIBM_ULPS}) {
      const isocloud_interval widened = isocloud_iv_make(isocloud_iv_down_by(r, ulps), isocloud_iv_up_by(r, ulps));
      if (!same_bits(widened, isocloud_iv_make(widened_down(r, ulps), widened_up(r, ulps))) &&
          ++differences <= 5)
        FAIL_CHECK(r << " widened by " << ulps << " ulps");
    }
  }
  CHECK(intervals.size() > 150);
  CHECK(differences == 0);
}
