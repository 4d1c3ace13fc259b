// One conformance suite for every back end of codegen/evaluator.h: each case
// runs once per back end (the interpreter, the JIT, emitted C). The oracles
// are ir::Interpreter, finite differences, sampled points and, for
// agreement, the interpreter back end. docs/backends.md states the rules.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>

#include "isocloud/codegen/evaluator.h"
#include "isocloud/codegen/scalar_program.h"
#include "isocloud/ir/derivative.h"
#include "isocloud/ir/interpreter.h"
#include "isocloud/ir/printer.h"
#include "support/boxes.h"
#include "support/finite_difference.h"
#include "support/library.h"
#include "support/random_expressions.h"
#include "support/rays.h"

using namespace isocloud;
using codegen::Backend;
using testing::Box;

template <Backend B>
struct On {
  static constexpr Backend backend = B;
};
DOCTEST_TYPE_TO_STRING_AS("interpreter", On<Backend::Interpreter>);
DOCTEST_TYPE_TO_STRING_AS("jit", On<Backend::Jit>);
DOCTEST_TYPE_TO_STRING_AS("emitted-c", On<Backend::EmittedC>);
#define EVERY_BACKEND On<Backend::Interpreter>, On<Backend::Jit>, On<Backend::EmittedC>

namespace {

using Point = std::array<double, 3>;

// Equal to the bit, or both NaN (of any payload).
bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}
bool same(isocloud_interval a, isocloud_interval b) { return same(a.lo, b.lo) && same(a.hi, b.hi); }

// A point value against ir::Interpreter's, which evaluates f as written:
// polynomial subexpressions in Horner form round differently
// (codegen/scalar_program.h), within value_tolerance of the sum of |terms|,
// which functions of them may amplify; these cases stay within 2^10 times
// value_tolerance of max(1, |f|).
bool close(double v, double reference) {
  return same(v, reference) ||
         std::fabs(v - reference) <= 0x1p10 * codegen::value_tolerance * std::max(1.0, std::fabs(reference));
}

// Whether r holds a point value, within close()'s tolerance for its rounding.
bool holds(isocloud_interval r, double v) {
  const double tolerance = 0x1p10 * codegen::value_tolerance * std::max(1.0, std::fabs(v));
  return testing::encloses(isocloud_iv_make(r.lo - tolerance, r.hi + tolerance), v);
}

std::vector<Point> random_points(std::mt19937& rng, double spread, int n) {
  std::uniform_real_distribution<double> t(-spread, spread);
  std::vector<Point> points(static_cast<std::size_t>(n));
  for (Point& p : points) p = {t(rng), t(rng), t(rng)};
  return points;
}

struct Columns {
  std::vector<double> x, y, z;
  explicit Columns(const std::vector<Point>& points) {
    for (const Point& p : points) {
      x.push_back(p[0]);
      y.push_back(p[1]);
      z.push_back(p[2]);
    }
  }
};

struct BoxColumns {
  std::vector<isocloud_interval> x, y, z;
  explicit BoxColumns(const std::vector<Box>& boxes) {
    for (const Box& b : boxes) {
      x.push_back(b.side[0]);
      y.push_back(b.side[1]);
      z.push_back(b.side[2]);
    }
  }
};

// An expression of the suite with where to sample it.
struct Case {
  std::string name;
  ir::NodeId f;
  double spread;  // points and box centres in [-spread, spread]^3
};

std::vector<Case> random_cases(ir::Graph& g, std::uint32_t seed, int count) {
  std::mt19937 rng(seed);
  std::vector<Case> cases;
  for (int i = 0; i < count; ++i) {
    const ir::NodeId f = testing::random_expression(g, rng, {.max_depth = 5, .functions = i % 3 != 0});
    cases.push_back({ir::to_formula(g, f, " "), f, 2.0});
  }
  return cases;
}

// Sums of random expressions long enough that the JIT builds them as chains
// of parts (more than 512 instructions, with and without the gradient), and
// a random polynomial whose monomials are shared across parts.
std::vector<Case> long_cases(ir::Graph& g, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Case> cases;
  for (int i = 0; i < 2; ++i) {
    ir::NodeId f = g.constant(0);
    for (int k = 0; k < 120; ++k)
      f = g.add(f, testing::random_expression(g, rng, {.max_depth = 4, .functions = i == 1}));
    cases.push_back({"a sum of 120 random expressions" + std::string(i == 1 ? " with functions" : ""), f, 2.0});
  }
  std::uniform_int_distribution<int> exponent(0, 6), coefficient(-99, 99);
  ir::NodeId f = g.constant(0);
  for (int k = 0; k < 400; ++k) {
    ir::NodeId term = g.constant(coefficient(rng));
    for (ir::NodeId v : {g.x(), g.y(), g.z()}) term = g.mul(term, g.pow_int(v, exponent(rng)));
    f = g.add(f, term);
  }
  cases.push_back({"a polynomial of 400 terms", f, 1.0});
  return cases;
}

std::vector<Case> library_cases(ir::Graph& g) {
  std::vector<Case> cases;
  for (const std::string& name : testing::source_library().names()) {
    const testing::LoadedSurface s = testing::load_surface(g, name);
    double spread = 0;
    for (int a = 0; a < 3; ++a) spread = std::max({spread, std::fabs(s.surface.box.lo[a]), std::fabs(s.surface.box.hi[a])});
    cases.push_back({name, s.root, spread});
  }
  return cases;
}

std::shared_ptr<const codegen::Evaluator> make(Backend b, ir::Graph& g, ir::NodeId f, const codegen::KernelSet& set = {}) {
  return codegen::make_evaluator(g, f, set, b);
}

// The back end the agreement cases compare against: the interpreter, or for
// the interpreter itself the JIT.
Backend reference_for(Backend b) { return b == Backend::Interpreter ? Backend::Jit : Backend::Interpreter; }

}  // namespace

TEST_CASE_TEMPLATE("batch kernels give the single kernels' results to the bit", T, EVERY_BACKEND) {
  ir::Graph g;
  std::mt19937 rng(11);
  std::vector<Case> cases = random_cases(g, 12, 12);
  for (Case& c : long_cases(g, 13)) cases.push_back(std::move(c));
  for (const Case& c : cases) {
    const auto e = make(T::backend, g, c.f, {.mean_value_parts = true});
    const std::vector<Point> points = random_points(rng, c.spread, 100);
    const Columns p(points);
    const std::size_t n = points.size();
    std::vector<double> batch(n), value(n), gx(n), gy(n), gz(n);
    e->batch(n, p.x.data(), p.y.data(), p.z.data(), batch.data());
    e->gradient_batch(n, p.x.data(), p.y.data(), p.z.data(), value.data(), gx.data(), gy.data(), gz.data());
    std::vector<Box> boxes;
    for (int i = 0; i < 64; ++i) boxes.push_back(testing::random_box(rng, c.spread));
    const BoxColumns b(boxes);
    std::vector<isocloud_interval> natural(boxes.size()), form(boxes.size()), parts(5 * boxes.size());
    e->interval_batch(boxes.size(), b.x.data(), b.y.data(), b.z.data(), natural.data());
    e->mean_value_batch(boxes.size(), b.x.data(), b.y.data(), b.z.data(), form.data());
    e->mean_value_parts(boxes.size(), b.x.data(), b.y.data(), b.z.data(), parts.data());
    int wrong = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double grad[3];
      const double v = e->gradient(p.x[i], p.y[i], p.z[i], grad);
      wrong += !same(batch[i], e->point(p.x[i], p.y[i], p.z[i])) || !same(value[i], v) || !same(v, batch[i]) ||
               !same(gx[i], grad[0]) || !same(gy[i], grad[1]) || !same(gz[i], grad[2]);
    }
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      wrong += !same(natural[i], e->interval(b.x[i], b.y[i], b.z[i])) ||
               !same(form[i], e->mean_value(b.x[i], b.y[i], b.z[i])) || !same(parts[i], form[i]);
      const isocloud_interval centre[3] = {isocloud_iv_const(isocloud_iv_mid(b.x[i])), isocloud_iv_const(isocloud_iv_mid(b.y[i])),
                                           isocloud_iv_const(isocloud_iv_mid(b.z[i]))};
      const isocloud_interval start = parts[boxes.size() + i];
      wrong += e->mean_value_is_natural() ? !same(start, isocloud_iv_entire())
                                          : !same(start, e->interval(centre[0], centre[1], centre[2]));
    }
    CHECK_MESSAGE(wrong == 0, c.name);
  }
}

// What the engine tests a node's children by (runtime/set_exclusion.h) must
// enclose: the gradient anywhere in the box, and f at the centre.
TEST_CASE_TEMPLATE("the mean-value parts enclose the gradient at points of the box and f at its centre", T, EVERY_BACKEND) {
  ir::Graph g;
  std::mt19937 rng(17);
  std::vector<Case> cases = random_cases(g, 18, 16);
  for (Case& c : library_cases(g)) cases.push_back(std::move(c));
  long long checked = 0;
  for (const Case& c : cases) {
    const auto e = make(T::backend, g, c.f, {.interval = false, .mean_value = false, .mean_value_parts = true});
    std::vector<Box> boxes;
    for (int i = 0; i < 32; ++i) boxes.push_back(testing::random_box(rng, c.spread));
    const BoxColumns b(boxes);
    const std::size_t n = boxes.size();
    std::vector<isocloud_interval> parts(5 * n);
    e->mean_value_parts(n, b.x.data(), b.y.data(), b.z.data(), parts.data());
    int wrong = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double centre[3] = {isocloud_iv_mid(b.x[i]), isocloud_iv_mid(b.y[i]), isocloud_iv_mid(b.z[i])};
      double grad[3];
      const double at_centre = e->gradient(centre[0], centre[1], centre[2], grad);
      wrong += std::isfinite(at_centre) && !holds(parts[n + i], at_centre);
      for (const Point& p : testing::points_in(boxes[i], rng, 8)) {
        e->gradient(p[0], p[1], p[2], grad);
        for (std::size_t a = 0; a < 3; ++a) {
          if (!std::isfinite(grad[a])) continue;
          ++checked;
          wrong += !holds(parts[(2 + a) * n + i], grad[a]);
        }
      }
    }
    CHECK_MESSAGE(wrong == 0, c.name);
  }
  CHECK(checked > 10000);
}

TEST_CASE_TEMPLATE("point values are the interpreter's within the stated tolerance, and gradients match finite differences", T, EVERY_BACKEND) {
  ir::Graph g;
  std::mt19937 rng(21);
  long long compared = 0;
  for (const Case& c : random_cases(g, 22, 20)) {
    const auto e = make(T::backend, g, c.f, {.gradient = true, .interval = false, .mean_value = false});
    ir::Interpreter reference(ir::Tape(g, std::vector<ir::NodeId>{c.f}));
    const testing::ScalarField field = [&](double x, double y, double z) { return reference(x, y, z); };
    int wrong = 0;
    for (const Point& p : random_points(rng, c.spread, 50)) {
      double grad[3];
      const double v = e->gradient(p[0], p[1], p[2], grad);
      wrong += !close(v, reference(p[0], p[1], p[2]));
      for (int a = 0; a < 3; ++a) {
        const std::optional<double> d = testing::central_difference(field, p, a, 1e-3);
        if (!d || !std::isfinite(grad[a])) continue;
        ++compared;
        wrong += std::fabs(grad[a] - *d) > 1e-5 * std::max(1.0, std::fabs(*d));
      }
    }
    CHECK_MESSAGE(wrong == 0, c.name);
  }
  CHECK(compared > 1000);
}

TEST_CASE_TEMPLATE("interval and mean-value enclosures hold every sampled value", T, EVERY_BACKEND) {
  ir::Graph g;
  std::mt19937 rng(31);
  long long checks = 0;
  for (const Case& c : random_cases(g, 32, 20)) {
    const auto e = make(T::backend, g, c.f);
    ir::Interpreter reference(ir::Tape(g, std::vector<ir::NodeId>{c.f}));
    int wrong = 0;
    for (int i = 0; i < 30; ++i) {
      const Box b = testing::random_box(rng, c.spread);
      const isocloud_interval natural = e->interval(b.side[0], b.side[1], b.side[2]);
      const isocloud_interval form = e->mean_value(b.side[0], b.side[1], b.side[2]);
      // Never wider than the natural enclosure (empty counts as narrower).
      wrong += !isocloud_iv_is_empty(form) && !(natural.lo <= form.lo && form.hi <= natural.hi);
      for (const Point& p : testing::points_in(b, rng, 40)) {
        const double v = reference(p[0], p[1], p[2]);
        wrong += !testing::encloses(natural, v) || !testing::encloses(form, v);
        ++checks;
      }
    }
    CHECK_MESSAGE(wrong == 0, c.name);
  }
  CHECK(checks > 20000);
}

TEST_CASE_TEMPLATE("enclosures of degenerate, huge, infinite and NaN boxes", T, EVERY_BACKEND) {
  ir::Graph g;
  std::mt19937 rng(41);
  const double inf = INFINITY;
  const std::vector<std::pair<isocloud_interval, std::vector<double>>> sides = {
      {{0.75, 0.75}, {0.75}},
      {{-0.0, 0.0}, {-0.0, 0.0}},
      {{-1e300, 1e300}, {-1e300, -1e10, -1, 0, 1e-300, 2.5, 1e200, 1e300}},
      {{0, inf}, {0, 1e-3, 1, 1e8, 1e300, inf}},
      {{-inf, inf}, {-inf, -1e300, -3, 0, 3, 1e300, inf}},
  };
  for (const Case& c : random_cases(g, 42, 30)) {
    const auto e = make(T::backend, g, c.f);
    ir::Interpreter reference(ir::Tape(g, std::vector<ir::NodeId>{c.f}));
    int wrong = 0;
    for (const auto& [side, samples] : sides) {
      const isocloud_interval other = {-1.5, 1.0};  // the other two sides
      for (int axis = 0; axis < 3; ++axis) {
        isocloud_interval box[3] = {other, other, other};
        box[axis] = side;
        const isocloud_interval natural = e->interval(box[0], box[1], box[2]);
        const isocloud_interval form = e->mean_value(box[0], box[1], box[2]);
        for (double s : samples) {
          for (double t : {-1.5, -0.25, 1.0}) {
            Point p = {t, t, t};
            p[axis] = s;
            const double v = reference(p[0], p[1], p[2]);
            wrong += !testing::encloses(natural, v) || !testing::encloses(form, v);
          }
        }
      }
    }
    // A box with NaN sides holds no point: an expression of x, y or z is
    // defined nowhere in it.
    const isocloud_interval nan = {NAN, NAN};
    const ir::Tape tape(g, std::vector<ir::NodeId>{c.f});
    const auto program = tape.instructions();
    if (std::any_of(program.begin(), program.end(), [](const ir::Instruction& in) { return in.op == ir::Op::Var; })) {
      wrong += !isocloud_iv_is_empty(e->interval(nan, nan, nan)) || !isocloud_iv_is_empty(e->mean_value(nan, nan, nan));
    }
    CHECK_MESSAGE(wrong == 0, c.name);
  }
}

// The JIT skips the tests for empty arguments in sums and products, and
// tests the sides f reads once, at the end (codegen/kernels.h,
// NonemptyOperations): an empty side f does not read leaves it non-empty,
// and an empty value from a partial operation still spreads.
TEST_CASE_TEMPLATE("an enclosure is empty where a side it reads is empty, or f is undefined", T, EVERY_BACKEND) {
  ir::Graph g;
  const ir::NodeId x = g.x(), z = g.z();  // neither reads y
  const ir::NodeId polynomial = g.sub(g.mul(g.pow_int(x, 3), g.chebyshev(4, z)), g.constant(0.5));  // reads x and z
  const ir::NodeId partial = g.add(g.mul(g.apply(ir::Op::Sqrt, g.sub(x, g.constant(2))), z), g.mul(z, z));  // sqrt(x - 2) z + z^2
  const isocloud_interval empty = {NAN, NAN}, side = {-1.0, 1.0};
  for (const ir::NodeId f : {polynomial, partial}) {
    const auto e = make(T::backend, g, f);
    for (int axis = 0; axis < 3; ++axis) {
      isocloud_interval box[3] = {side, side, side};
      box[axis] = empty;
      const bool reads = axis != 1;
      // x in [-1, 1] makes sqrt(x - 2) empty everywhere.
      const bool expected_empty = f == partial || reads;
      CHECK(isocloud_iv_is_empty(e->interval(box[0], box[1], box[2])) == expected_empty);
      // The form falls back to the natural enclosure where it is empty.
      CHECK(isocloud_iv_is_empty(e->mean_value(box[0], box[1], box[2])) == expected_empty);
    }
    const isocloud_interval whole = e->interval(side, side, side);
    CHECK(isocloud_iv_is_empty(whole) == (f == partial));
  }
}

TEST_CASE_TEMPLATE("a kernel that was not asked for throws std::logic_error", T, EVERY_BACKEND) {
  ir::Graph g;
  const ir::NodeId f = g.add(g.mul(g.x(), g.y()), g.z());
  const auto e = make(T::backend, g, f, {.gradient = false, .interval = true, .mean_value = false});
  CHECK(e->backend() == T::backend);
  CHECK(e->point(2, 3, 4) == 10);
  double grad[3];
  CHECK_THROWS_AS(e->gradient(1, 2, 3, grad), std::logic_error);
  const isocloud_interval u = {0, 1};
  CHECK(e->interval(u, u, u).hi >= 2);
  CHECK_THROWS_AS(e->mean_value(u, u, u), std::logic_error);
  const double ray[6] = {0, 0, 0, 1, 1, 1};
  isocloud_interval value, slope;
  CHECK_THROWS_AS(e->ray_batch(1, ray, &u, &value, &slope), std::logic_error);
}

TEST_CASE_TEMPLATE("the ray kernel of a discontinuous f is the natural enclosure, with an unknown slope", T,
                   EVERY_BACKEND) {
  ir::Graph g;
  const ir::NodeId sphere = g.sub(g.add(g.add(g.pow_int(g.x(), 2), g.pow_int(g.y(), 2)), g.pow_int(g.z(), 2)), g.constant(1));
  const ir::NodeId f = g.add(sphere, g.mul(g.constant(0.25), g.apply(ir::Op::Sign, g.x())));
  const auto e = make(T::backend, g, f, {.ray = true});
  std::mt19937 rng(71);
  int wrong = 0, finite = 0;
  for (int r = 0; r < 20; ++r) {
    const testing::Ray ray = testing::random_ray(rng);
    const std::vector<isocloud_interval> t = testing::random_segments(rng, 8);
    std::vector<isocloud_interval> value(t.size()), slope(t.size());
    e->ray_batch(t.size(), ray.data(), t.data(), value.data(), slope.data());
    for (std::size_t i = 0; i < t.size(); ++i) {
      const auto b = testing::ray_box(ray, t[i]);
      wrong += !same(value[i], e->interval(b[0], b[1], b[2])) || slope[i].lo != -INFINITY || slope[i].hi != INFINITY;
      finite += std::isfinite(value[i].lo) && std::isfinite(value[i].hi);
    }
  }
  CHECK(wrong == 0);
  CHECK(finite == 160);
}

namespace {

// How many results of each kernel differ from the reference's in any bit.
struct Disagreements {
  long long values = 0, gradients = 0, intervals = 0, mean_values = 0, rays = 0;
  long long total() const { return values + gradients + intervals + mean_values + rays; }
};

// Segments of random rays through the cube of the case, 8 per ray as the ray caster asks.
long long ray_disagreements(const codegen::Evaluator& e, const codegen::Evaluator& reference, const Case& c,
                            std::mt19937& rng) {
  long long d = 0;
  for (int r = 0; r < 12; ++r) {
    const testing::Ray ray = testing::random_ray(rng, c.spread);
    const std::vector<isocloud_interval> t = testing::random_segments(rng, 8);
    std::vector<isocloud_interval> value[2], slope[2];
    const codegen::Evaluator* both[2] = {&e, &reference};
    for (int k = 0; k < 2; ++k) {
      value[k].resize(t.size()), slope[k].resize(t.size());
      both[k]->ray_batch(t.size(), ray.data(), t.data(), value[k].data(), slope[k].data());
    }
    for (std::size_t i = 0; i < t.size(); ++i) d += !same(value[0][i], value[1][i]) || !same(slope[0][i], slope[1][i]);
  }
  return d;
}

Disagreements compare(const codegen::Evaluator& e, const codegen::Evaluator& reference, const Case& c,
                      std::mt19937& rng) {
  Disagreements d;
  const Columns p(random_points(rng, c.spread, 200));
  const std::size_t n = p.x.size();
  std::vector<double> v[2], gx[2], gy[2], gz[2];
  std::vector<Box> boxes;
  for (int i = 0; i < 100; ++i) boxes.push_back(testing::random_box(rng, c.spread));
  // And boxes with one empty side, where f is empty if it reads that side.
  for (std::size_t i = 0; i < 6; ++i) {
    boxes.push_back(boxes[i]);
    boxes.back().side[i % 3] = {NAN, NAN};
  }
  const BoxColumns b(boxes);
  std::vector<isocloud_interval> natural[2], form[2], parts[2];
  const codegen::Evaluator* both[2] = {&e, &reference};
  for (int k = 0; k < 2; ++k) {
    v[k].resize(n), gx[k].resize(n), gy[k].resize(n), gz[k].resize(n);
    both[k]->gradient_batch(n, p.x.data(), p.y.data(), p.z.data(), v[k].data(), gx[k].data(), gy[k].data(),
                            gz[k].data());
    natural[k].resize(boxes.size()), form[k].resize(boxes.size()), parts[k].resize(5 * boxes.size());
    both[k]->interval_batch(boxes.size(), b.x.data(), b.y.data(), b.z.data(), natural[k].data());
    both[k]->mean_value_batch(boxes.size(), b.x.data(), b.y.data(), b.z.data(), form[k].data());
    both[k]->mean_value_parts(boxes.size(), b.x.data(), b.y.data(), b.z.data(), parts[k].data());
  }
  for (std::size_t i = 0; i < parts[0].size(); ++i) d.mean_values += !same(parts[0][i], parts[1][i]);
  for (std::size_t i = 0; i < n; ++i) {
    d.values += !same(v[0][i], v[1][i]);
    d.gradients += !same(gx[0][i], gx[1][i]) || !same(gy[0][i], gy[1][i]) || !same(gz[0][i], gz[1][i]);
  }
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    d.intervals += !same(natural[0][i], natural[1][i]);
    d.mean_values += !same(form[0][i], form[1][i]);
  }
  return d;
}

void check_agreement(Backend backend, ir::Graph& g, const std::vector<Case>& cases, const codegen::KernelSet& set) {
  std::mt19937 rng(61), ray_rng(62);
  for (const Case& c : cases) {
    const auto e = make(backend, g, c.f, set);
    const auto reference = make(reference_for(backend), g, c.f, set);
    Disagreements d = compare(*e, *reference, c, rng);
    d.rays = ray_disagreements(*e, *reference, c, ray_rng);
    CHECK_MESSAGE(d.total() == 0, c.name << ": values " << d.values << ", gradients " << d.gradients
                                         << ", intervals " << d.intervals << ", mean values " << d.mean_values
                                         << ", rays " << d.rays);
  }
}

}  // namespace

TEST_CASE_TEMPLATE("every back end computes the reference's results to the bit on library surfaces", T,
                   EVERY_BACKEND) {
  ir::Graph g;
  check_agreement(T::backend, g, library_cases(g), {.vectorized_intervals = true, .mean_value_parts = true, .ray = true});
}

TEST_CASE_TEMPLATE("every back end computes the reference's results to the bit on random expressions", T,
                   EVERY_BACKEND) {
  ir::Graph g;
  check_agreement(T::backend, g, random_cases(g, 52, 60), {.mean_value_parts = true, .ray = true});
}

TEST_CASE_TEMPLATE("every back end computes the reference's results to the bit on long expressions", T,
                   EVERY_BACKEND) {
  ir::Graph g;
  const std::vector<Case> cases = long_cases(g, 53);
  check_agreement(T::backend, g, cases, {.vectorized_intervals = true, .mean_value_parts = true, .ray = true});
  check_agreement(T::backend, g, cases, {.mean_value_parts = true, .ray = true});
}

TEST_CASE("emitted C without a C compiler fails with a clear error") {
  ir::Graph g;
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", "/nonexistent", 1);
  std::string message;
  try {
    codegen::make_evaluator(g, g.x(), {}, Backend::EmittedC);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  setenv("PATH", path.c_str(), 1);
  CHECK(message.find("cannot run 'cc'") != std::string::npos);
}

TEST_CASE("back ends are named") {
  for (Backend b : codegen::all_backends) CHECK(codegen::parse_backend(codegen::backend_name(b)) == b);
  CHECK(codegen::parse_backend("emitted-c") == Backend::EmittedC);
  CHECK_FALSE(codegen::parse_backend("llvm").has_value());
}

TEST_CASE("the JIT refuses an expression past its length limit at once, naming the limit") {
  ir::Graph g;
  ir::NodeId f = g.constant(0);
  for (int k = 1; k <= 12000; ++k) f = g.add(f, g.mul(g.constant(k), g.pow_int(g.add(g.x(), g.constant(k)), 2)));
  CHECK_THROWS_WITH_AS(codegen::make_evaluator(g, f, {}, Backend::Jit),
                       doctest::Contains("too long to compile: its kernels have"), std::runtime_error);
  const auto interpreted = codegen::make_evaluator(g, f, {}, Backend::Interpreter);
  CHECK(std::isfinite(interpreted->point(0.5, 0, 0)));
}
