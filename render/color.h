// Colours: parsing what a user types, and the diverging colour map of the
// curvature plots.
#pragma once

#include <string>

namespace isocloud::render {

struct Rgb {
  float r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

// A name ("gold", "steelblue", ...), "#rrggbb", or "r,g,b" with components
// in [0, 1]. Throws std::invalid_argument saying what is accepted.
Rgb parse_color(const std::string& text);

// The colour of t in [-1, 1] on a blue-white-red map, white at 0 (values
// outside are clamped, NaN gives grey).
Rgb diverging(double t);

}  // namespace isocloud::render
