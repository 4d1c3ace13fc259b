#include "quandary_search.h"

#include <algorithm>
#include <cmath>

namespace isocloud::runtime {

namespace {

using Vec = std::array<double, 3>;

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

QuandarySearch::Walk QuandarySearch::walk_from(const Vec& x, double value, const Vec& gradient) {
  const double slope = length(gradient);
  return {x, value, gradient, slope, std::isfinite(value) && std::isfinite(slope) && slope > 0};
}

bool distant(double centre_value, double centre_slope, double half_diagonal) {
  return std::isfinite(centre_value) && std::isfinite(centre_slope) &&
         std::fabs(centre_value) > distant_ratio * half_diagonal * centre_slope;
}

void QuandarySearch::evaluate(const SurfaceFunctions& f, std::size_t n) {
  if (n == 0) return;
  f.gradient_batch(n, at_[0].data(), at_[1].data(), at_[2].data(), value_[0].data(), value_[1].data(), value_[2].data(),
                   value_[3].data());
}

std::uint64_t QuandarySearch::search(const SurfaceFunctions& f, std::size_t n, const Node* nodes, Result* results) {
  nodes_ = nodes;
  results_ = results;
  std::uint64_t evaluations = start(f, n);
  // Each round: down the gradient to the Newton point, then to the minimum of
  // the parabola through f, its slope and that point; the better of the two
  // starts the next round.
  for (int round = 0; round < rounds; ++round) {
    const std::size_t m = newton_points(n);
    if (m == 0) break;
    evaluate(f, m);
    const std::size_t second = parabola_points(m);
    evaluate(f, second);
    take_minima(second);
    for (std::size_t i = 0; i < n; ++i) {
      if (walk_[i].active) walk_[i] = next_[i];
    }
    evaluations += m + second;
  }
  return evaluations;
}

void QuandarySearch::found(std::size_t i, const Vec& a, double fa, const Vec& b, double fb) {
  results_[i].found = true;
  results_[i].point = root_between(a, fa, b, fb);
  walk_[i].active = false;
}

// f and its gradient at every node's centre: the distance test's figures and
// the walks' starts; a centre of the other sign is already a find.
std::uint64_t QuandarySearch::start(const SurfaceFunctions& f, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t a = 0; a < 3; ++a) at_[a][i] = 0.5 * (nodes_[i].lo[a] + nodes_[i].hi[a]);
  }
  evaluate(f, n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec centre{at_[0][i], at_[1][i], at_[2][i]}, g{value_[1][i], value_[2][i], value_[3][i]};
    const double s = nodes_[i].sign, value = s * value_[0][i];
    walk_[i] = walk_from(centre, value, g);
    results_[i] = {false, centre, value_[0][i], walk_[i].slope};
    if (value <= 0) found(i, nodes_[i].nearest, s * nodes_[i].nearest_value, centre, value);
  }
  return n;
}

// Each active walk's Newton point along its line, clamped to its node, into
// at_; returns how many.
std::size_t QuandarySearch::newton_points(std::size_t n) {
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Walk& w = walk_[i];
    if (!w.active) continue;
    const double s = nodes_[i].sign, slope = w.slope;
    direction_[i] = {-s * w.gradient[0] / slope, -s * w.gradient[1] / slope, -s * w.gradient[2] / slope};
    exit_[i] = exit_distance(w.x, direction_[i], nodes_[i]);
    newton_[i] = std::min(w.value / slope, exit_[i]);
    if (!(newton_[i] > 0)) {
      w.active = false;
      continue;
    }
    const Vec y = along(w.x, direction_[i], newton_[i]);
    for (std::size_t a = 0; a < 3; ++a) at_[a][m] = y[a];
    node_of_[m++] = i;
  }
  return m;
}

// The Newton points' values: a find, or the parabola's minimum beyond the
// point (clamped to the node) into at_; returns how many minima.
std::size_t QuandarySearch::parabola_points(std::size_t m) {
  std::size_t second = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = node_of_[k];
    const Walk& w = walk_[i];
    const Vec y{at_[0][k], at_[1][k], at_[2][k]};
    next_[i] = walk_from(y, nodes_[i].sign * value_[0][k], {value_[1][k], value_[2][k], value_[3][k]});
    if (next_[i].value <= 0) {
      found(i, w.x, w.value, y, next_[i].value);
      continue;
    }
    const double t = newton_[i], slope = w.slope;
    const double curvature = (next_[i].value - w.value + slope * t) / (t * t);
    const double minimum = curvature > 0 ? std::min(slope / (2 * curvature), exit_[i]) : exit_[i];
    if (!(minimum > t) || !std::isfinite(minimum)) continue;
    const Vec z = along(w.x, direction_[i], minimum);
    for (std::size_t a = 0; a < 3; ++a) at_[a][second] = z[a];
    node_of_[second++] = i;
  }
  return second;
}

// The minima's values: a find, or the next round's start where lower than
// the Newton point.
void QuandarySearch::take_minima(std::size_t second) {
  for (std::size_t k = 0; k < second; ++k) {
    const std::size_t i = node_of_[k];
    const double v = nodes_[i].sign * value_[0][k];
    const Vec z{at_[0][k], at_[1][k], at_[2][k]};
    if (v <= 0) {
      const Walk& from = std::isfinite(next_[i].value) ? next_[i] : walk_[i];
      found(i, from.x, from.value, z, v);
    } else if (v < next_[i].value) {
      next_[i] = walk_from(z, v, {value_[1][k], value_[2][k], value_[3][k]});
    }
  }
}

}  // namespace isocloud::runtime
