// Curvature of the level surfaces of f, as expressions in the same Graph.
#pragma once

#include "isocloud/ir/derivative.h"

namespace isocloud::ir {

enum class Curvature { Gauss, Mean };

// K = (grad f . adj(H) . grad f) / |grad f|^4 (Goldman, "Curvature formulas for
// implicit curves and surfaces", 2005). A sphere of radius r has K = 1/r^2.
NodeId gaussian_curvature(Differentiator& d, NodeId f);

// H = (|grad f|^2 trace(H) - grad f . H . grad f) / (2 |grad f|^3), i.e.
// div(grad f / |grad f|) / 2: positive where the surface bends away from the
// side where f > 0, so a sphere of radius r with f < 0 inside has H = 1/r.
NodeId mean_curvature(Differentiator& d, NodeId f);

NodeId curvature(Differentiator& d, NodeId f, Curvature kind);

// The curvature surface K(f) - k = 0 (or H(f) - k). Applying it to its own
// result gives the curvature surface of a curvature surface.
NodeId curvature_surface(Differentiator& d, NodeId f, Curvature kind, double k);

}  // namespace isocloud::ir
