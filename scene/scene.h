// What to draw, as plain values that front ends build and the Session
// memoises on: the surfaces, the curves between them, the colour field,
// clipping and the box. Comparable with ==, hashable (hash.h).
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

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

struct Scene {
  std::vector<SurfaceSource> surfaces;     // the first `shown` are drawn; the others only meet them in curves
  std::vector<std::pair<int, int>> curves;  // f_i = f_j = 0, drawn with the first surface
  std::optional<runtime::Box> box;          // empty: the first surface's own box
  std::optional<Expression> color_by;       // "gauss", "mean" or a formula; empty: front and back colours
  std::optional<Expression> clip;           // keeps where this formula is <= 0
  std::optional<runtime::Box> clip_box;     // keeps the points inside it
  std::size_t shown = 1;                    // the first `shown` surfaces are drawn (all_surfaces: every one)
  // With a clip: the side it hides (clip > 0) drawn as well, moved by this
  // distance along the clip's mean unit normal over the cut (docs/rendering.md).
  std::optional<double> explode;
  bool operator==(const Scene&) const = default;
};

// The scene of one surface.
Scene scene_of(SurfaceSource surface);

}  // namespace isocloud::scene
