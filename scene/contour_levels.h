// Which levels a contour draws, from its field's values on the cloud.
#pragma once

#include <vector>

#include "isocloud/scene/scene.h"

namespace isocloud::scene {

// More levels than this is a mistake (an --every far below the field's range).
inline constexpr std::size_t max_contour_levels = 1000;

// contour.levels where given; else every integer multiple of contour.every
// within the range of `values` (their finite ones); else ten levels spread
// evenly over it, at the middles of ten equal parts. `robust`: the range is
// the 2nd to 98th percentile (curvature blows up at singular points). No
// levels where no value is finite. Throws std::runtime_error for more than
// max_contour_levels levels or an every that is not positive.
std::vector<double> contour_levels(const Contour& contour, const std::vector<float>& values, bool robust);

}  // namespace isocloud::scene
