#include "quandary_search.h"

#include <algorithm>
#include <cmath>

namespace isocloud::runtime {

namespace {

using Vec = std::array<double, 3>;

// Where a node's search stands: at x, with s f(x) > 0 and grad f there.
struct Walk {
  Vec x;
  double value;  // s f(x)
  Vec gradient;
  bool active;
};

constexpr int rounds = 2;

Vec along(const Vec& x, const Vec& d, double t) { return {x[0] + t * d[0], x[1] + t * d[1], x[2] + t * d[2]}; }

// The largest t >= 0 with x + t d in the node's closed box.
double exit_distance(const Vec& x, const Vec& d, const QuandarySearch::Node& node) {
  double t = INFINITY;
  for (std::size_t a = 0; a < 3; ++a) {
    if (d[a] > 0) t = std::min(t, (node.hi[a] - x[a]) / d[a]);
    if (d[a] < 0) t = std::min(t, (node.lo[a] - x[a]) / d[a]);
  }
  return std::max(t, 0.0);
}

// The zero of the linear interpolation between a (s f = fa > 0) and b
// (s f = fb <= 0): on the segment, b itself where fb = 0.
Vec root_between(const Vec& a, double fa, const Vec& b, double fb) {
  const double t = fa / (fa - fb);
  return along(a, {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, std::isfinite(t) ? std::min(t, 1.0) : 1.0);
}

double length(const Vec& g) { return std::hypot(g[0], g[1], g[2]); }

}  // namespace

bool distant(double centre_value, double centre_slope, double half_diagonal) {
  return std::isfinite(centre_value) && std::isfinite(centre_slope) &&
         std::fabs(centre_value) > distant_ratio * half_diagonal * centre_slope;
}

void QuandarySearch::evaluate(const SurfaceFunctions& f, std::size_t n) {
  f.gradient_batch(n, at_[0].data(), at_[1].data(), at_[2].data(), value_[0].data(), value_[1].data(), value_[2].data(),
                   value_[3].data());
}

std::uint64_t QuandarySearch::search(const SurfaceFunctions& f, std::size_t n, const Node* nodes, Result* results) {
  std::array<Walk, capacity> walk{};
  std::uint64_t evaluations = n;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t a = 0; a < 3; ++a) at_[a][i] = 0.5 * (nodes[i].lo[a] + nodes[i].hi[a]);
  }
  evaluate(f, n);
  const auto found = [&](std::size_t i, const Vec& a, double fa, const Vec& b, double fb) {
    results[i].found = true;
    results[i].point = root_between(a, fa, b, fb);
    walk[i].active = false;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Vec centre{at_[0][i], at_[1][i], at_[2][i]}, g{value_[1][i], value_[2][i], value_[3][i]};
    const double s = nodes[i].sign, value = s * value_[0][i], slope = length(g);
    results[i] = {false, centre, value_[0][i], slope};
    walk[i] = {centre, value, g, std::isfinite(value) && std::isfinite(slope) && slope > 0};
    if (value <= 0) found(i, nodes[i].nearest, s * nodes[i].nearest_value, centre, value);
  }
  // Each round: down the gradient to the Newton point, then to the minimum of
  // the parabola through f, its slope and that point; the better of the two
  // starts the next round.
  std::array<Vec, capacity> direction{};
  std::array<double, capacity> newton{}, exit{};
  std::array<Walk, capacity> next{};
  for (int round = 0; round < rounds; ++round) {
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      Walk& w = walk[i];
      if (!w.active) continue;
      const double s = nodes[i].sign, slope = length(w.gradient);
      direction[i] = {-s * w.gradient[0] / slope, -s * w.gradient[1] / slope, -s * w.gradient[2] / slope};
      exit[i] = exit_distance(w.x, direction[i], nodes[i]);
      newton[i] = std::min(w.value / slope, exit[i]);
      if (!(newton[i] > 0)) {
        w.active = false;
        continue;
      }
      const Vec y = along(w.x, direction[i], newton[i]);
      for (std::size_t a = 0; a < 3; ++a) at_[a][m] = y[a];
      node_of_[m++] = i;
    }
    if (m == 0) break;
    evaluate(f, m);
    evaluations += m;
    std::size_t second = 0;
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t i = node_of_[k];
      const Walk& w = walk[i];
      const double s = nodes[i].sign, v = s * value_[0][k];
      const Vec y{at_[0][k], at_[1][k], at_[2][k]};
      const Vec g{value_[1][k], value_[2][k], value_[3][k]};
      next[i] = {y, v, g, std::isfinite(v) && std::isfinite(length(g)) && length(g) > 0};
      if (v <= 0) {
        found(i, w.x, w.value, y, v);
        continue;
      }
      const double t = newton[i], slope = length(w.gradient);
      const double curvature = (v - w.value + slope * t) / (t * t);
      const double minimum = curvature > 0 ? std::min(slope / (2 * curvature), exit[i]) : exit[i];
      if (!(minimum > t) || !std::isfinite(minimum)) continue;
      const Vec z = along(w.x, direction[i], minimum);
      for (std::size_t a = 0; a < 3; ++a) at_[a][second] = z[a];
      node_of_[second++] = i;
    }
    if (second > 0) {
      evaluate(f, second);
      evaluations += second;
    }
    for (std::size_t k = 0; k < second; ++k) {
      const std::size_t i = node_of_[k];
      const double v = nodes[i].sign * value_[0][k];
      const Vec z{at_[0][k], at_[1][k], at_[2][k]};
      if (v <= 0) {
        const Walk& from = std::isfinite(next[i].value) ? next[i] : walk[i];
        found(i, from.x, from.value, z, v);
      } else if (v < next[i].value) {
        const Vec g{value_[1][k], value_[2][k], value_[3][k]};
        next[i] = {z, v, g, std::isfinite(length(g)) && length(g) > 0};
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (walk[i].active) walk[i] = next[i];
    }
  }
  return evaluations;
}

}  // namespace isocloud::runtime
