// The exploded view of a clipped scene (the paper's Figs. 18b, 20 and 21:
// "sliced ... and translated to show inner detail"): the side a clip hides,
// drawn as well, moved away from the kept side.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "isocloud/codegen/evaluator.h"
#include "isocloud/ir/graph.h"
#include "isocloud/render/drawing.h"
#include "isocloud/runtime/engine.h"

namespace isocloud::scene {

// Copies of the points on the side of a clip that it hides.
struct ExplodedSide {
  runtime::PointList points;        // moved
  std::vector<std::size_t> from;    // the index in the cloud of each copy's point
  std::vector<render::Mark> marks;  // Shown, or Cut within the band of the clipping surface
  std::array<double, 3> shift{};    // the translation every copy was moved by
};

// The points where `clip` >= 0 (and inside `clip_box`, if given), those
// within `band` of the clipping surface marked Cut, all moved by `distance`
// along the direction of the clip: the mean unit gradient of `clip` over
// the cut points of both sides (for a plane, its normal), one rigid
// translation so that the piece stays whole. Where no point is cut, the mean
// over the moved points; where that mean vanishes, nothing moves.
ExplodedSide explode_side(ir::Graph& graph, ir::NodeId clip, const std::optional<runtime::Box>& clip_box,
                          const runtime::PointList& points, const std::vector<render::Mark>& kept, double band,
                          double distance, codegen::Backend backend, int threads = 0);

}  // namespace isocloud::scene
