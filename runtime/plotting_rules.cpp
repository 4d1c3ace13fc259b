#include "isocloud/runtime/plotting_rules.h"

#include <algorithm>
#include <cmath>

namespace isocloud::runtime::rules {

bool changes_sign(const Corners& corner) {
  bool negative = false, positive = false;
  for (double v : corner) {
    negative = negative || v <= 0;
    positive = positive || v >= 0;
  }
  return negative && positive;
}

double corner_spread(const Corners& corner) {
  double s = 0;
  for (double v : corner) s = std::max(s, std::fabs(v));
  return s;
}

double lattice_coordinate(double lo, double hi, std::int64_t i, int depth) {
  return lo + (hi - lo) * (static_cast<double>(i) * std::ldexp(1.0, -depth));  // i * 2^-depth is exact
}

std::array<double, 3> node_centre(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  return {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
}

std::array<double, 3> edge_root_centroid(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                                         const Corners& corner) {
  std::array<double, 3> sum{0, 0, 0};
  int roots = 0;
  for (int a = 0; a < 8; ++a) {
    for (int axis = 0; axis < 3; ++axis) {
      const int b = a | (1 << axis);
      if (b == a) continue;  // each edge once, from its lower corner
      const double fa = corner[static_cast<std::size_t>(a)], fb = corner[static_cast<std::size_t>(b)];
      if (!((fa <= 0 && fb >= 0) || (fa >= 0 && fb <= 0)) || fa == fb) continue;
      const double t = fa / (fa - fb);
      if (!std::isfinite(t)) continue;  // an infinite corner value (a pole on the corner)
      for (std::size_t k = 0; k < 3; ++k) {
        const double from = ((a >> k) & 1) != 0 ? hi[k] : lo[k];
        sum[k] += static_cast<int>(k) == axis ? from + t * (hi[k] - from) : from;
      }
      ++roots;
    }
  }
  if (roots == 0) return node_centre(lo, hi);
  for (double& s : sum) s /= roots;
  return sum;
}

// One smooth sheet through the node keeps every corner within sqrt(3)/2 node
// widths of it, so |grad| h >= 1.15 max|f| to first order; below half that,
// f varies to second order.
bool singular(double gradient_length, double h, double spread) {
  return !(gradient_length * h > 0.5 * spread) || !std::isfinite(gradient_length);
}

bool nearly_parallel(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const double cross = std::hypot(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
  const double scale = std::hypot(a[0], a[1], a[2]) * std::hypot(b[0], b[1], b[2]);
  return !(cross > parallel_sine * scale) || !std::isfinite(scale);
}

double closeness(Closeness kind, double value, double gradient_length) {
  return kind == Closeness::Value ? std::fabs(value) : std::fabs(value) / gradient_length;
}

double set_closeness(std::span<const double> per_function) {
  double c = 0;
  for (double v : per_function) {
    if (std::isnan(v)) return v;
    c = std::max(c, v);
  }
  return c;
}

bool meets(const Box& region, const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  for (std::size_t a = 0; a < 3; ++a) {
    if (!(lo[a] <= region.hi[a] && hi[a] >= region.lo[a])) return false;
  }
  return true;
}

}  // namespace isocloud::runtime::rules
