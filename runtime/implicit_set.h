// What the engine plots: the common zeros of one function (a surface f = 0)
// or two (a curve f = g = 0, where two surfaces meet).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "isocloud/runtime/surface_functions.h"

namespace isocloud::runtime {

// What a point belongs to: a surface f = 0, a curve f = g = 0 between two
// surfaces, or a contour line drawn on a surface.
enum class ObjectKind : std::uint8_t { Surface = 0, Curve = 1, Contour = 2 };

inline constexpr std::size_t max_set_functions = 2;

// The functions are referred to, not copied: they must outlive every run on
// the set. A node may hold the set when every function can vanish in it.
struct ImplicitSet {
  std::vector<std::reference_wrapper<const SurfaceFunctions>> functions;  // 1: a surface; 2: a curve
  ObjectKind kind = ObjectKind::Surface;  // Surface for one function, Curve for two
  std::uint8_t object = 0;                // written into every point
};

// Throws std::invalid_argument unless the set is one function of kind
// Surface or two of kind Curve.
void check_set(const ImplicitSet& set);

}  // namespace isocloud::runtime
