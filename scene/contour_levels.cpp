#include "isocloud/scene/contour_levels.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace isocloud::scene {

namespace {

// Six significant digits, for messages.
std::string short_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// The least and greatest finite value, or the 2nd and 98th percentiles.
std::vector<double> range_of(const std::vector<float>& values, bool robust) {
  std::vector<float> finite;
  for (float v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  if (finite.empty()) return {};
  const auto at = [&](double q) {
    const auto k = finite.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(finite.size() - 1));
    std::nth_element(finite.begin(), k, finite.end());
    return static_cast<double>(*k);
  };
  return robust ? std::vector<double>{at(0.02), at(0.98)} : std::vector<double>{at(0), at(1)};
}

}  // namespace

std::vector<double> contour_levels(const Contour& contour, const std::vector<float>& values, bool robust) {
  if (!contour.levels.empty()) return contour.levels;
  const std::vector<double> range = range_of(values, robust);
  if (range.empty()) return {};
  const double lo = range[0], hi = range[1];
  std::vector<double> levels;
  if (contour.every) {
    const double d = *contour.every;
    if (!(d > 0)) throw std::runtime_error("contour of " + contour.field.text + ": the spacing of its levels must be positive");
    const double first = std::ceil(lo / d), last = std::floor(hi / d);
    if (last - first + 1 > static_cast<double>(max_contour_levels))
      throw std::runtime_error("contour of " + contour.field.text + ": levels every " + short_number(d) + " would be more than " +
                               std::to_string(max_contour_levels) + " over its range [" + short_number(lo) + ", " +
                               short_number(hi) + "]");
    for (double k = first; k <= last; ++k) levels.push_back(k * d);
    return levels;
  }
  for (int k = 0; k < 10; ++k) levels.push_back(lo + (k + 0.5) * (hi - lo) / 10);
  return levels;
}

}  // namespace isocloud::scene
