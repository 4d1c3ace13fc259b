// What to draw, as plain values that front ends build and the Session
// memoises on: the surfaces, the curves between them, the colour field,
// clipping, the box and the contour lines. Comparable with ==, hashable (hash.h).
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "isocloud/render/color.h"
#include "isocloud/render/contours.h"
#include "isocloud/runtime/surface_functions.h"

namespace isocloud::scene {

// A formula as the user typed it, with where it came from (an option's or a
// field's name), which positioned error reports begin with.
struct Expression {
  std::string origin = "formula";
  std::string text;
  bool operator==(const Expression&) const = default;
};

// A surface: a formula, the name of a library surface or the path of a
// .surf file, with parameter values "NAME=VALUE" (constant expressions).
struct SurfaceSource {
  Expression formula;
  std::vector<std::string> defines;
  bool operator==(const SurfaceSource&) const = default;
};

// Scene::shown for every surface of the scene.
inline constexpr std::size_t all_surfaces = std::numeric_limits<std::size_t>::max();
// Contour lines g = c on the drawn surface (Section V). g is "gauss",
// "mean", a formula in x, y, z, or a surface name or .surf file (its
// formula). The levels: `levels` where given, else every multiple of
// `every` in g's range on the cloud, else ten spread evenly over that range
// (for curvature its 2nd to 98th percentile).
struct Contour {
  Expression field{"--contour", ""};
  std::vector<double> levels;
  std::optional<double> every;
  render::ContourSpace space = render::ContourSpace::Image;
  double width = 1.5;  // pixels
  render::Rgb color = render::parse_color("black");
  bool operator==(const Contour&) const = default;
};

struct Scene {
  std::vector<SurfaceSource> surfaces;     // the first `shown` are drawn; the others only meet them in curves
  std::vector<std::pair<int, int>> curves;  // f_i = f_j = 0, drawn with the first surface
  std::optional<runtime::Box> box;          // empty: the first surface's own box
  std::optional<Expression> color_by;       // "gauss", "mean" or a formula; empty: front and back colours
  std::optional<double> color_range;        // the field value drawn fully saturated; empty: symmetric_range's
  std::optional<Expression> clip;           // keeps where this formula is <= 0
  std::optional<runtime::Box> clip_box;     // keeps the points inside it
  std::size_t shown = 1;                    // the first `shown` surfaces are drawn (all_surfaces: every one)
  // With a clip: the side it hides (clip > 0) drawn as well, moved by this
  // distance along the clip's mean unit normal over the cut (docs/rendering.md).
  std::optional<double> explode;
  std::vector<Contour> contours;            // drawn on the first surface; they leave the cloud as it is
  bool operator==(const Scene&) const = default;
};

// The scene of one surface.
Scene scene_of(SurfaceSource surface);

}  // namespace isocloud::scene
