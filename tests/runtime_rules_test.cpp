// The plotting rules and the Gauss-Newton step, against independent oracles.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "isocloud/runtime/curve_projection.h"
#include "isocloud/runtime/plotting_rules.h"

using namespace isocloud::runtime;

namespace {

using Vec = std::array<double, 3>;

double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec cross(const Vec& a, const Vec& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }

// The corners of a node from lo to hi of the linear function n.p + c.
rules::Corners linear_corners(const Vec& n, double c, const Vec& lo, const Vec& hi) {
  rules::Corners corner{};
  for (int k = 0; k < 8; ++k) {
    Vec p{};
    for (std::size_t a = 0; a < 3; ++a) p[a] = ((k >> a) & 1) != 0 ? hi[a] : lo[a];
    corner[static_cast<std::size_t>(k)] = dot(n, p) + c;
  }
  return corner;
}

// The edge-root centroid as the definition reads, edge by edge with
// branches: the oracle for the branch-free one.
Vec centroid_by_definition(const Vec& lo, const Vec& hi, const rules::Corners& corner) {
  Vec sum{0, 0, 0};
  int roots = 0;
  for (int a = 0; a < 8; ++a) {
    for (int axis = 0; axis < 3; ++axis) {
      const int b = a | (1 << axis);
      if (b == a) continue;
      const double fa = corner[static_cast<std::size_t>(a)], fb = corner[static_cast<std::size_t>(b)];
      if (!((fa <= 0 && fb >= 0) || (fa >= 0 && fb <= 0)) || fa == fb || !std::isfinite(fa) || !std::isfinite(fb)) continue;
      const double t = (0.5 * fa) / (0.5 * fa - 0.5 * fb);
      if (!std::isfinite(t)) continue;
      for (std::size_t k = 0; k < 3; ++k) {
        const double from = ((a >> k) & 1) != 0 ? hi[k] : lo[k];
        sum[k] += static_cast<int>(k) == axis ? from + t * (hi[k] - from) : from;
      }
      ++roots;
    }
  }
  if (roots == 0) return rules::node_centre(lo, hi);
  for (double& s : sum) s /= roots;
  return sum;
}

}  // namespace

TEST_CASE("property: the branch-free edge-root centroid is the definition's, bit for bit, on spicy corners") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> value(-1, 1);
  std::uniform_int_distribution<int> kind(0, 9);
  const double spicy[] = {std::numeric_limits<double>::quiet_NaN(), INFINITY, -INFINITY, 0.0, -0.0,
                          std::numeric_limits<double>::denorm_min(), -std::numeric_limits<double>::max()};
  const Vec lo{-0.5, 0.0, -1e-3}, hi{-0.25, 0.125, 0.0};
  for (int trial = 0; trial < 20000; ++trial) {
    rules::Corners corner{};
    for (double& v : corner) {
      const int k = kind(rng);
      v = k < 7 && trial % 2 == 0 ? spicy[k] : value(rng);
    }
    const Vec fast = rules::edge_root_centroid(lo, hi, corner), oracle = centroid_by_definition(lo, hi, corner);
    for (std::size_t a = 0; a < 3; ++a) CHECK(std::bit_cast<std::uint64_t>(fast[a]) == std::bit_cast<std::uint64_t>(oracle[a]));
  }
}

TEST_CASE("property: centroids in a batch are each node's alone, bit for bit") {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> value(-1, 1), corner_at(-2, 2), side(1e-3, 0.5);
  const double spicy[] = {std::numeric_limits<double>::quiet_NaN(), INFINITY, 0.0, -0.0};
  for (std::size_t n : {std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{37}, std::size_t{64}}) {
    // Room to the next multiple of rules::column_lanes, which holds NaN: what is there must not matter.
    const std::size_t room = n + rules::column_lanes;
    std::array<std::vector<double>, 3> lo_column, hi_column, centroid;
    std::array<std::vector<double>, 8> corner_column;
    rules::CentroidColumns batch{};
    for (std::size_t a = 0; a < 3; ++a) {
      for (auto* column : {&lo_column[a], &hi_column[a], &centroid[a]}) column->assign(room, std::numeric_limits<double>::quiet_NaN());
      batch.lo[a] = lo_column[a].data();
      batch.hi[a] = hi_column[a].data();
      batch.centroid[a] = centroid[a].data();
    }
    for (std::size_t k = 0; k < 8; ++k) {
      corner_column[k].assign(room, std::numeric_limits<double>::quiet_NaN());
      batch.corner[k] = corner_column[k].data();
    }
    std::vector<Vec> alone;
    for (std::size_t i = 0; i < n; ++i) {
      Vec lo{}, hi{};
      for (std::size_t a = 0; a < 3; ++a) {
        lo[a] = corner_at(rng);
        hi[a] = lo[a] + side(rng);
        lo_column[a][i] = lo[a];
        hi_column[a][i] = hi[a];
      }
      rules::Corners corner{};
      for (std::size_t k = 0; k < 8; ++k) {
        corner[k] = rng() % 5 == 0 ? spicy[rng() % 4] : value(rng);
        corner_column[k][i] = corner[k];
      }
      alone.push_back(rules::edge_root_centroid(lo, hi, corner));
    }
    rules::edge_root_centroids(n, batch);
    int wrong = 0;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t a = 0; a < 3; ++a)
        wrong += std::bit_cast<std::uint64_t>(centroid[a][i]) != std::bit_cast<std::uint64_t>(alone[i][a]);
    }
    CHECK_MESSAGE(wrong == 0, n);
  }
}

TEST_CASE("property: a batch of unit normals is each gradient over its std::hypot, bit for bit, 0 where that fails") {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> exponent(-1074, 1023);
  const double spicy[] = {0.0, -0.0, std::numeric_limits<double>::denorm_min(), -1e-310, 1e300, -1e308,
                          INFINITY, -INFINITY, std::numeric_limits<double>::quiet_NaN()};
  const auto component = [&] {
    const int pick = static_cast<int>(rng() % 4);
    if (pick == 0) return spicy[rng() % std::size(spicy)];
    if (pick == 1) return std::ldexp(unit(rng), exponent(rng));  // any magnitude, subnormals included
    return unit(rng);
  };
  for (std::size_t n : {std::size_t{1}, std::size_t{5}, std::size_t{64}, std::size_t{203}}) {
    std::array<std::vector<double>, 3> g;
    for (auto& column : g) column.assign(n + rules::column_lanes, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < n; ++i) {
      for (auto& column : g) column[i] = component();
    }
    const std::array<std::vector<double>, 3> given = g;
    rules::unit_normals(n, g[0].data(), g[1].data(), g[2].data());
    int wrong = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double length = std::hypot(given[0][i], given[1][i], given[2][i]);
      for (std::size_t a = 0; a < 3; ++a) {
        const double expected = length > 0 && std::isfinite(length) ? given[a][i] / length : 0.0;
        wrong += std::bit_cast<std::uint64_t>(g[a][i]) != std::bit_cast<std::uint64_t>(expected);
      }
    }
    CHECK_MESSAGE(wrong == 0, n);
  }
}

TEST_CASE("property: a value's sample bits: finite and <= 0, finite and >= 0, finite, zero") {
  const double values[] = {-2.0,
                           -0.0,
                           0.0,
                           3.0,
                           std::numeric_limits<double>::denorm_min(),
                           -std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           INFINITY,
                           -INFINITY,
                           std::numeric_limits<double>::quiet_NaN()};
  for (double v : values) {
    CAPTURE(v);
    const std::uint8_t bits = rules::sample_bits(v);
    CHECK(((bits & rules::AtMostZero) != 0) == (std::isfinite(v) && v <= 0));
    CHECK(((bits & rules::AtLeastZero) != 0) == (std::isfinite(v) && v >= 0));
    CHECK(((bits & rules::Finite) != 0) == std::isfinite(v));
    CHECK(((bits & rules::Zero) != 0) == (v == 0));
  }
}

TEST_CASE("property: a sign change is a corner <= 0 and a corner >= 0, NaN corners counting as neither") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> value(-1, 1);
  std::uniform_int_distribution<int> kind(0, 5);
  for (int trial = 0; trial < 2000; ++trial) {
    rules::Corners corner{};
    for (double& v : corner) {
      const int k = kind(rng);
      v = k == 0 ? std::numeric_limits<double>::quiet_NaN() : k == 1 ? 0.0 : value(rng);
    }
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, spread = 0;
    for (double v : corner) {
      if (std::isnan(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      spread = std::max(spread, std::fabs(v));
    }
    CHECK(rules::changes_sign(corner) == (lo <= 0 && hi >= 0));
    CHECK(rules::corner_spread(corner) == spread);
  }
}

TEST_CASE("property: the lattice gives the same double for the same point at every depth, and the box's lower end") {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> end(-3, 3);
  for (int trial = 0; trial < 500; ++trial) {
    const double a = end(rng), b = a + 0.1 + std::fabs(end(rng));
    const int depth = static_cast<int>(rng() % 15) + 1;
    const auto i = static_cast<std::int64_t>(rng() % (1U << depth));
    CHECK(rules::lattice_coordinate(a, b, i, depth) == rules::lattice_coordinate(a, b, 2 * i, depth + 1));
    CHECK(rules::lattice_coordinate(a, b, i, depth) == rules::lattice_coordinate(a, b, 4 * i, depth + 2));
    CHECK(rules::lattice_coordinate(a, b, 0, depth) == a);
    // lo + (hi - lo) rounds, so the upper end is only within an ulp of hi
    CHECK(rules::lattice_coordinate(a, b, std::int64_t{1} << depth, depth) == doctest::Approx(b).epsilon(1e-15));
  }
}

TEST_CASE("property: the edge-root centroid of a plane lies on it, inside the node, without roots, the centre") {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1, 1);
  const Vec lo{0.25, -0.5, 1.0}, hi{0.5, -0.25, 1.5};
  const Vec centre = rules::node_centre(lo, hi);
  CHECK(centre == Vec{0.375, -0.375, 1.25});
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec n{u(rng), u(rng), u(rng)};
    Vec q{};  // a point of the plane, inside the node
    for (std::size_t a = 0; a < 3; ++a) q[a] = lo[a] + (hi[a] - lo[a]) * (0.5 + 0.5 * u(rng));
    const rules::Corners corner = linear_corners(n, -dot(n, q), lo, hi);
    const Vec p = rules::edge_root_centroid(lo, hi, corner);
    CHECK(std::fabs(dot(n, p) - dot(n, q)) <= 1e-12);
    for (std::size_t a = 0; a < 3; ++a) CHECK((p[a] >= lo[a] && p[a] <= hi[a]));
    // one smooth sheet is never singular at its render point (h: the node's largest side, as the engine passes it)
    CHECK_FALSE(rules::singular(std::sqrt(dot(n, n)), hi[2] - lo[2], rules::corner_spread(corner)));
  }
  CHECK(rules::edge_root_centroid(lo, hi, linear_corners({1, 0, 0}, 5, lo, hi)) == centre);
}

TEST_CASE("singular where two sheets cross: f = x y at the crossing, and where the gradient is not finite") {
  const double h = 0.1;
  const Vec lo{-0.05, -0.05, 0}, hi{0.05, 0.05, 0.1};
  rules::Corners corner{};
  for (int k = 0; k < 8; ++k) {
    const double x = (k & 1) != 0 ? hi[0] : lo[0], y = ((k >> 1) & 1) != 0 ? hi[1] : lo[1];
    corner[static_cast<std::size_t>(k)] = x * y;
  }
  CHECK(rules::singular(0.0, h, rules::corner_spread(corner)));  // grad (y, x) = 0 at the centre
  CHECK(rules::singular(std::numeric_limits<double>::infinity(), h, 1.0));
  CHECK(rules::singular(std::numeric_limits<double>::quiet_NaN(), h, 1.0));
}

TEST_CASE("property: gradients are nearly parallel when the sine of their angle is below the bound") {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> angle(0, 3.14159);
  for (int trial = 0; trial < 1000; ++trial) {
    const double t = angle(rng), length = 0.01 + angle(rng);
    const Vec a{2, 0, 0}, b{length * std::cos(t), length * std::sin(t), 0};
    if (std::fabs(std::sin(t) - rules::parallel_sine) < 1e-9) continue;
    CHECK(rules::nearly_parallel(a, b) == (std::sin(t) < rules::parallel_sine));
  }
  CHECK(rules::nearly_parallel({1, 2, 3}, {0, 0, 0}));
}

TEST_CASE("pruning: three closer neighbours that may hold the set make a false positive") {
  CHECK_FALSE(rules::false_positive(2));
  CHECK(rules::false_positive(3));
  CHECK(rules::false_positive(26));
}

TEST_CASE("property: closeness is |f| or, for a plane, the exact distance, a set's is its largest, NaN wins") {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec n{u(rng), u(rng), u(rng)}, p{u(rng), u(rng), u(rng)};
    const double c = u(rng), f = dot(n, p) + c, length = std::sqrt(dot(n, n));
    // the distance from p to the plane n.x + c = 0, from the foot of the perpendicular
    Vec foot{};
    for (std::size_t a = 0; a < 3; ++a) foot[a] = p[a] - f * n[a] / dot(n, n);
    const double distance = std::sqrt(dot({p[0] - foot[0], p[1] - foot[1], p[2] - foot[2]}, {p[0] - foot[0], p[1] - foot[1], p[2] - foot[2]}));
    CHECK(rules::closeness(Closeness::Distance, f, length) == doctest::Approx(distance).epsilon(1e-12));
    CHECK(rules::closeness(Closeness::Value, f, length) == std::fabs(f));
    const std::array<double, 2> both{std::fabs(f), std::fabs(c)};
    CHECK(rules::set_closeness(both) == std::max(std::fabs(f), std::fabs(c)));
  }
  const std::array<double, 2> with_nan{1.0, std::numeric_limits<double>::quiet_NaN()};
  CHECK(std::isnan(rules::set_closeness(with_nan)));
}

TEST_CASE("property: boxes meet when their overlap on every axis is not empty") {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 1000; ++trial) {
    isocloud::runtime::Box region;
    Vec lo{}, hi{};
    bool overlap = true;
    for (std::size_t a = 0; a < 3; ++a) {
      const double p = u(rng), q = u(rng), r = u(rng), s = u(rng);
      region.lo[a] = std::min(p, q);
      region.hi[a] = std::max(p, q);
      lo[a] = std::min(r, s);
      hi[a] = std::max(r, s);
      overlap = overlap && std::max(region.lo[a], lo[a]) <= std::min(region.hi[a], hi[a]);
    }
    CHECK(rules::meets(region, lo, hi) == overlap);
  }
  CHECK(rules::meets({{0, 0, 0}, {1, 1, 1}}, {1, 1, 1}, {2, 2, 2}));  // closed boxes: a shared corner meets
}

TEST_CASE("property: for two planes, one Gauss-Newton step lands on their line, perpendicular to it") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  int steps = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Vec a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, p{u(rng), u(rng), u(rng)};
    const double ca = u(rng), cb = u(rng);
    const Vec line = cross(a, b);
    if (std::sqrt(dot(line, line)) < 0.1 * std::sqrt(dot(a, a) * dot(b, b))) continue;
    Vec step{};
    REQUIRE(gauss_newton_step(dot(a, p) + ca, a, dot(b, p) + cb, b, step));
    const Vec q{p[0] + step[0], p[1] + step[1], p[2] + step[2]};
    CHECK(std::fabs(dot(a, q) + ca) < 1e-12);
    CHECK(std::fabs(dot(b, q) + cb) < 1e-12);
    CHECK(std::fabs(dot(step, line)) < 1e-12);
    ++steps;
  }
  CHECK(steps > 300);
  Vec step{};
  CHECK_FALSE(gauss_newton_step(1, {1, 0, 0}, 2, {2, 0, 0}, step));  // parallel planes: no line
}
