#include "isocloud/runtime/curve_projection.h"

#include <algorithm>
#include <cmath>

#include "vec3.h"

namespace isocloud::runtime {

bool gauss_newton_step(double f, const std::array<double, 3>& grad_f, double g, const std::array<double, 3>& grad_g,
                       std::array<double, 3>& step) {
  const std::array<double, 3>& a = grad_f;
  const std::array<double, 3>& b = grad_g;
  // det(J J^T) = |a x b|^2, from the cross product: |a|^2 |b|^2 - (a.b)^2
  // would cancel where the gradients are nearly parallel.
  const std::array<double, 3> c = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  const double det = dot(c, c);
  if (!(det > 0) || !std::isfinite(det)) return false;
  const double aa = dot(a, a), bb = dot(b, b), ab = dot(a, b);
  const double la = (-f * bb + g * ab) / det;
  const double lb = (-g * aa + f * ab) / det;
  for (std::size_t k = 0; k < 3; ++k) step[k] = la * a[k] + lb * b[k];
  return std::isfinite(la) && std::isfinite(lb);
}

// Whether point i is within `reach` sides of its start on every axis.
bool CurveProjector::within(const std::array<double*, 3>& points, std::size_t i, const std::array<double, 3>& sides,
                            double reach) const {
  for (std::size_t a = 0; a < 3; ++a) {
    if (!(std::fabs(points[a][i] - start_[a][i]) <= reach * sides[a])) return false;
  }
  return true;
}

std::uint64_t CurveProjector::project(const SurfaceFunctions& f, const SurfaceFunctions& g, std::size_t n,
                                      const std::array<double, 3>& sides, const std::array<double*, 3>& points,
                                      bool* on_curve) {
  const double tolerance = 1e-6 * std::max({sides[0], sides[1], sides[2]});
  std::uint64_t evaluations = 0;
  std::size_t active = n;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t a = 0; a < 3; ++a) start_[a][i] = points[a][i];
    active_[i] = true;
    on_curve[i] = false;
  }
  for (int s = 0; s <= max_steps && active > 0; ++s) {
    const SurfaceFunctions* both[2] = {&f, &g};
    for (std::size_t k = 0; k < 2; ++k) {
      auto& v = values_[k];
      both[k]->gradient_batch(n, points[0], points[1], points[2], v[0].data(), v[1].data(), v[2].data(),
                              v[3].data());
    }
    evaluations += 2 * n;
    const auto finish = [&](std::size_t i, bool converged) {
      on_curve[i] = converged;
      active_[i] = false;
      --active;
    };
    const auto& vf = values_[0];
    const auto& vg = values_[1];
    for (std::size_t i = 0; i < n; ++i) {
      if (!active_[i]) continue;
      std::array<double, 3> step{};
      if (s == max_steps ||
          !gauss_newton_step(vf[0][i], {vf[1][i], vf[2][i], vf[3][i]}, vg[0][i], {vg[1][i], vg[2][i], vg[3][i]}, step)) {
        finish(i, false);
      } else if (std::hypot(step[0], step[1], step[2]) <= tolerance) {
        finish(i, within(points, i, sides, accept));
      } else {
        for (std::size_t a = 0; a < 3; ++a) points[a][i] += step[a];
        if (!within(points, i, sides, wander)) finish(i, false);
      }
    }
  }
  return evaluations;
}

}  // namespace isocloud::runtime
