// Scalar fields over the cloud, for colouring and clipping: an expression
// compiled once by the chosen back end and evaluated at every point in batches.
#pragma once

#include <optional>
#include <vector>

#include "isocloud/codegen/evaluator.h"
#include "isocloud/ir/graph.h"
#include "isocloud/render/renderer.h"
#include "isocloud/runtime/engine.h"

namespace isocloud::scene {

// The expression's value at each point (NaN where it is undefined), on
// `threads` threads (0: all cores).
std::vector<float> evaluate_at_points(ir::Graph& graph, ir::NodeId expression, const runtime::PointList& points,
                                      codegen::Backend backend, int threads = 0);
// The same with an evaluator compiled already (point and batch kernels).
std::vector<float> evaluate_at_points(const codegen::Evaluator& expression, const runtime::PointList& points, int threads = 0);

// The value at which the diverging map saturates: the 98th percentile of
// |field|, so that the blow-up at singular points does not wash out the rest.
double symmetric_range(const std::vector<float>& field);

struct Clipping {
  std::optional<ir::NodeId> surface;    // keeps the points where it is <= 0
  std::optional<runtime::Box> box;      // keeps the points inside it
};

// Which points a clipping keeps; those within `band` of the clipping
// surface (by its first-order distance |c| / |grad c|) are marked Cut, so
// the cut shows in a colour of its own.
std::vector<render::Mark> clip_marks(ir::Graph& graph, const Clipping& clipping, const runtime::PointList& points, double band,
                                     codegen::Backend backend, int threads = 0);
// The same with the clipping surface's evaluator compiled already (with
// its gradient kernels; null: no clipping surface).
std::vector<render::Mark> clip_marks(const codegen::Evaluator* surface, const std::optional<runtime::Box>& box,
                                     const runtime::PointList& points, double band, int threads = 0);

}  // namespace isocloud::scene
