// Boxes for formulas that name a library surface (@name): the named surface's
// box, widened where the formula's zero set (a curvature surface of it, say)
// runs out of it.
#pragma once

#include "isocloud/runtime/surface_functions.h"

namespace isocloud::scene {

// Each step widens the box this many times about its centre, up to max_box_growth in all.
inline constexpr double box_growth = 1.5;
inline constexpr double max_box_growth = 4;

// Whether f = 0 is seen to cross the boundary of `box`: each face is cut as a
// quadtree into up to 4^levels cells, a cell that the exclusion test excludes
// is not cut further (so f = 0 certainly misses it), and a crossing is a last
// cell that the test keeps and over whose corners and centre f changes sign.
// A false answer can miss a piece of the zero set that meets a face cell
// without changing sign at its samples. Single-threaded.
bool reaches_boundary(const runtime::SurfaceFunctions& f, const runtime::Box& box, int levels = 5);

// `box` widened by box_growth, step after step, while f = 0 reaches its
// boundary, at most to max_box_growth times its sides.
runtime::Box fitted_box(const runtime::SurfaceFunctions& f, runtime::Box box);

}  // namespace isocloud::scene
