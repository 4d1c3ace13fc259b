// How to compute a scene's point cloud: the engine's options and the back
// end that compiles the evaluators. A plain value: comparable, hashable.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "isocloud/codegen/evaluator.h"
#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/surface_compiler.h"

namespace isocloud::scene {

struct Run {
  int depth = 9;  // from runtime::min_plot_depth to runtime::max_plot_depth
  runtime::ExclusionTest test = runtime::ExclusionTest::MeanValue;
  bool prune = true;
  runtime::RenderPoint render_point = runtime::RenderPoint::Centroid;
  runtime::Closeness closeness = runtime::Closeness::Value;
  std::size_t max_points = runtime::default_point_budget;
  codegen::Backend backend = codegen::Backend::Jit;
  // Only the plotting nodes meeting this region are computed: the lattice
  // stays the box's, so the points are the whole box's there (EngineOptions::region).
  std::optional<runtime::Box> region;
  std::vector<runtime::HalfSpace> half_spaces;  // and meeting each of these (EngineOptions::half_spaces)
  bool operator==(const Run&) const = default;
};

}  // namespace isocloud::scene
