// The ray kernel (KernelSet::ray): sound at sampled points of random rays,
// the same in batches of any length and with or without vectorisation, and
// tighter than the natural enclosure where the ray caster needs it, near
// grazing crossings of a surface.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "isocloud/codegen/evaluator.h"
#include "isocloud/ir/printer.h"
#include "support/library.h"
#include "support/random_expressions.h"
#include "support/rays.h"

using namespace isocloud;
using testing::Ray;

namespace {

using Point = std::array<double, 3>;

std::shared_ptr<const codegen::Evaluator> jit(ir::Graph& g, ir::NodeId f, bool vectorized = true) {
  return codegen::make_evaluator(g, f, {.vectorized_intervals = vectorized, .ray = true}, codegen::Backend::Jit);
}

// Whether r holds v up to `slack`; a NaN v (f undefined there) needs nothing.
bool encloses_within(isocloud_interval r, double v, double slack) {
  if (std::isnan(v)) return true;
  if (isocloud_iv_is_empty(r)) return false;
  return r.lo - slack <= v && v <= r.hi + slack;
}

double width(isocloud_interval r) { return r.hi - r.lo; }

struct Segments {
  std::vector<isocloud_interval> t, value, slope;
  explicit Segments(std::vector<isocloud_interval> segments)
      : t(std::move(segments)), value(t.size()), slope(t.size()) {}
  void evaluate(const codegen::Evaluator& e, const Ray& ray) {
    e.ray_batch(t.size(), ray.data(), t.data(), value.data(), slope.data());
  }
};

// The ends, the midpoint and random parameters of t.
std::vector<double> parameters_in(isocloud_interval t, std::mt19937& rng, int random) {
  std::vector<double> s = {t.lo, t.hi, isocloud_iv_mid(t)};
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < random; ++i) s.push_back(std::fmin(t.lo + u(rng) * (t.hi - t.lo), t.hi));
  return s;
}

struct SoundnessCount {
  long long values = 0, slopes = 0, skipped = 0, wrong = 0;
};

// Checks f(o + s d) against value and grad f . d against slope at sampled s.
// The point o + s d is rounded, off the exact ray by an ulp or so, and f moves
// by about |grad f| times that: the slack allows four times as much.
void check_segment(const codegen::Evaluator& e, const Ray& ray, isocloud_interval t, isocloud_interval value,
                   isocloud_interval slope, std::mt19937& rng, SoundnessCount& count) {
  for (double s : parameters_in(t, rng, 20)) {
    const Point p = testing::ray_point(ray, s);
    double grad[3];
    const double v = e.gradient(p[0], p[1], p[2], grad);
    double value_slack = 0, slope_slack = 0, directional = 0;
    for (int k = 0; k < 3; ++k) {
      value_slack += std::fabs(grad[k]) * (std::fabs(ray[k]) + std::fabs(s * ray[k + 3]));
      directional += grad[k] * ray[k + 3];
      slope_slack += std::fabs(grad[k] * ray[k + 3]);
    }
    if (std::isnan(v)) continue;  // f undefined at the point
    if (!std::isfinite(value_slack)) {
      ++count.skipped;
      continue;
    }
    count.wrong += !encloses_within(value, v, 0x1p-50 * value_slack + 1e-300);
    count.wrong += !encloses_within(slope, directional, 0x1p-48 * slope_slack + 1e-300);
    ++count.values;
    count.slopes += std::isfinite(slope.lo) && std::isfinite(slope.hi);
  }
}

}  // namespace

TEST_CASE("the ray kernel encloses f and its slope at points sampled on random rays") {
  std::mt19937 rng(101);
  SoundnessCount count;
  for (int i = 0; i < 120; ++i) {
    ir::Graph g;
    const ir::NodeId f = testing::random_expression(g, rng, {.max_depth = 5, .functions = i % 3 != 0});
    const auto e = jit(g, f, i % 2 == 0);
    const long long before = count.wrong;
    for (int r = 0; r < 10; ++r) {
      const Ray ray = testing::random_ray(rng);
      Segments s(testing::random_segments(rng, 8));
      s.evaluate(*e, ray);
      for (std::size_t k = 0; k < s.t.size(); ++k) check_segment(*e, ray, s.t[k], s.value[k], s.slope[k], rng, count);
    }
    CHECK_MESSAGE(count.wrong == before, ir::to_formula(g, f, " "));
  }
  MESSAGE(count.values << " values, " << count.slopes << " finite slopes, " << count.skipped << " skipped");
  CHECK(count.values > 150000);
  CHECK(count.slopes > 100000);
  CHECK(count.skipped * 20 < count.values);
}

// Every batch length up to three vectors of eight, and 64: the vectorised
// kernel's last vector is masked, and it must write the n results and
// nothing past them.
TEST_CASE("the ray kernel gives each segment the same result in any batch, vectorised or not, and writes only n") {
  std::mt19937 rng(102);
  const isocloud_interval untouched = isocloud_iv_make(-7, 7);
  for (int i = 0; i < 40; ++i) {
    ir::Graph g;
    const ir::NodeId f = testing::random_expression(g, rng);
    const auto vectorized = jit(g, f, true), scalar = jit(g, f, false);
    const Ray ray = testing::random_ray(rng);
    const std::size_t n = i < 25 ? static_cast<std::size_t>(i) : 64;
    Segments all(testing::random_segments(rng, static_cast<int>(n) + 9)), other(all.t);
    std::fill(all.value.begin(), all.value.end(), untouched);
    std::fill(all.slope.begin(), all.slope.end(), untouched);
    vectorized->ray_batch(n, ray.data(), all.t.data(), all.value.data(), all.slope.data());
    other.evaluate(*scalar, ray);
    int wrong = 0;
    for (std::size_t k = 0; k < n; ++k) {
      Segments one({all.t[k]});
      one.evaluate(*vectorized, ray);
      wrong += std::memcmp(&one.value[0], &all.value[k], sizeof(isocloud_interval)) != 0 ||
               std::memcmp(&one.slope[0], &all.slope[k], sizeof(isocloud_interval)) != 0 ||
               std::memcmp(&other.value[k], &all.value[k], sizeof(isocloud_interval)) != 0 ||
               std::memcmp(&other.slope[k], &all.slope[k], sizeof(isocloud_interval)) != 0;
    }
    for (std::size_t k = n; k < all.t.size(); ++k)
      wrong += std::memcmp(&untouched, &all.value[k], sizeof untouched) != 0 || std::memcmp(&untouched, &all.slope[k], sizeof untouched) != 0;
    CHECK_MESSAGE(wrong == 0, ir::to_formula(g, f, " "));
  }
}

namespace {

Point scaled(const Point& a, double c) { return {c * a[0], c * a[1], c * a[2]}; }
Point plus(const Point& a, const Point& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
double dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Point unit(const Point& a) { return scaled(a, 1 / std::sqrt(dot(a, a))); }

// A point of f = 0 near `start`, by Newton steps along the gradient.
Point on_surface(const codegen::Evaluator& e, Point p) {
  for (int i = 0; i < 30; ++i) {
    double grad[3];
    const double v = e.gradient(p[0], p[1], p[2], grad);
    const Point g = {grad[0], grad[1], grad[2]};
    p = plus(p, scaled(g, -v / dot(g, g)));
  }
  return p;
}

// The ray that crosses f = 0 at `p` (at s = 1) at the angle whose sine is
// `steepness`, along the tangent direction nearest `toward`.
Ray crossing(const codegen::Evaluator& e, const Point& p, const Point& toward, double steepness) {
  double grad[3];
  e.gradient(p[0], p[1], p[2], grad);
  const Point n = unit({grad[0], grad[1], grad[2]});
  const Point tangent = unit(plus(toward, scaled(n, -dot(toward, n))));
  const Point d = plus(scaled(tangent, std::sqrt(1 - steepness * steepness)), scaled(n, steepness));
  return {p[0] - d[0], p[1] - d[1], p[2] - d[2], d[0], d[1], d[2]};
}

// The least, over segments of width w centred on the crossing, of how many
// times narrower the ray kernel's value is than the natural enclosure of the
// segment's box.
double least_gain(const codegen::Evaluator& e, const Ray& ray, double w) {
  double least = INFINITY;
  for (double shift : {-0.4, 0.0, 0.3}) {
    Segments s({isocloud_iv_make(1 + (shift - 0.5) * w, 1 + (shift + 0.5) * w)});
    s.evaluate(e, ray);
    const auto b = testing::ray_box(ray, s.t[0]);
    least = std::fmin(least, width(e.interval(b[0], b[1], b[2])) / width(s.value[0]));
  }
  return least;
}

}  // namespace

TEST_CASE("near a grazing crossing the ray kernel is many times narrower than the natural enclosure") {
  struct Crossing {
    const char* surface;
    Point start, toward;
  };
  for (const Crossing& c : {Crossing{"sphere", {0.5, 0.6, 0.62}, {-0.8, 0.6, 1.0}},
                            Crossing{"steiner", {0.3, 0.4, 0.5}, {1.0, -0.5, 0.2}}}) {
    ir::Graph g;
    const testing::LoadedSurface s = testing::load_surface(g, c.surface);
    const auto e = jit(g, s.root);
    const Point p = on_surface(*e, c.start);
    REQUIRE(std::fabs(e->point(p[0], p[1], p[2])) < 1e-12);
    const Ray ray = crossing(*e, p, c.toward, 0.05);  // about 3 degrees
    for (double w : {1e-3, 1e-6}) {
      const double gain = least_gain(*e, ray, w);
      MESSAGE(std::string(c.surface) << ", width " << w << ": " << gain << " times narrower");
      CHECK(gain > 8);
    }
  }
}

TEST_CASE("the slope excludes 0 where a ray crosses the sphere transversally, and a point's value is tight") {
  ir::Graph g;
  const testing::LoadedSurface sphere = testing::load_surface(g, "sphere");
  const auto e = jit(g, sphere.root);
  const Ray ray = crossing(*e, unit({0.3, -0.5, 0.7}), {1, 0, 0}, 0.5);
  Segments s({isocloud_iv_make(0.9, 1.1), isocloud_iv_make(1 - 1e-3, 1 + 1e-3), isocloud_iv_make(1, 1)});
  s.evaluate(*e, ray);
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    CAPTURE(k);
    CHECK(s.slope[k].lo > 0);  // f grows along the ray: it leaves the ball
    if (k < 2) CHECK((s.value[k].lo < 0 && s.value[k].hi > 0));
  }
  // At a point, the value is f's rounding error and no more.
  CHECK(width(s.value[2]) < 1e-14);
  CHECK(width(s.slope[2]) < 1e-13);
}
