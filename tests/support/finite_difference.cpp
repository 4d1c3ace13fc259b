#include "finite_difference.h"

#include <algorithm>
#include <cmath>

namespace isocloud::testing {

namespace {

double five_point(const ScalarField& f, std::array<double, 3> p, int axis, double h) {
  const auto at = [&](double t) {
    std::array<double, 3> q = p;
    q[axis] += t;
    return f(q[0], q[1], q[2]);
  };
  return (8.0 * (at(h) - at(-h)) - (at(2 * h) - at(-2 * h))) / (12.0 * h);
}

}  // namespace

std::optional<double> central_difference(const ScalarField& f, std::array<double, 3> p, int axis, double h,
                                         double agreement) {
  const double coarse = five_point(f, p, axis, h);
  const double fine = five_point(f, p, axis, h / 2);
  if (!std::isfinite(coarse) || !std::isfinite(fine)) return std::nullopt;
  if (std::fabs(coarse - fine) > agreement * std::max(1.0, std::fabs(fine))) return std::nullopt;
  return fine;
}

}  // namespace isocloud::testing
