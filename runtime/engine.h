// The octree-and-prune engine of Balsys, Harbinson and Suffern (TVCG 2012,
// Section II; docs/algorithm.md): from a surface to a point cloud on it.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "isocloud/runtime/large_allocator.h"
#include "isocloud/runtime/surface_functions.h"

namespace isocloud::runtime {

// The limits of a run, the same for every front end.
inline constexpr int min_plot_depth = 2;
inline constexpr int max_plot_depth = 16;
inline constexpr std::size_t default_point_budget = 50'000'000;
inline constexpr std::size_t max_point_budget = 2'000'000'000;

enum class RenderPoint { Center, Centroid };
// Closeness of a neighbour to the surface in the pruning test: |f| (the
// paper), or the first-order distance |f| / |grad f|.
enum class Closeness { Value, Distance };

struct EngineOptions {
  Box box;
  int depth = 9;  // plot depth: the box is cut into 2^depth cells a side
  bool prune = true;
  RenderPoint render_point = RenderPoint::Centroid;
  Closeness closeness = Closeness::Value;
  int threads = 0;  // 0: all cores
  std::size_t max_points = default_point_budget;
  const std::atomic<bool>* cancel = nullptr;           // set to stop early
  std::function<void(double fraction)> progress = {};  // called from one thread at a time
};

// Per-point flags.
enum PointFlag : std::uint8_t {
  SignChange = 1,  // the plotting node's corners change sign
  Quandary = 2,    // kept although its corners do not change sign (rays, cusps, isolated points)
  Singular = 4,    // no meaningful normal: the gradient (nearly) vanishes, or the node is a quandary
};

// What a point belongs to: a surface f = 0, a curve f = g = 0 between two
// surfaces, or a contour line drawn on a surface.
enum class ObjectKind : std::uint8_t { Surface = 0, Curve = 1, Contour = 2 };

struct CloudPoint {
  float position[3];
  float normal[3];  // unit gradient, or 0 at singular points
  std::uint8_t flags;
  std::uint8_t depth;  // the plot depth it was found at: its node's side is the box's over 2^depth
  ObjectKind kind;
  std::uint8_t object;  // which of the scene's objects of that kind
};
static_assert(sizeof(CloudPoint) == 28);

using PointList = std::vector<CloudPoint, LargeAllocator<CloudPoint>>;

struct DepthStats {
  std::uint64_t nodes = 0;               // nodes whose children were tested
  std::uint64_t interval_evaluations = 0;  // exclusion tests of boxes
  std::uint64_t point_evaluations = 0;
};

// Why a run ended.
enum class StopReason : std::uint8_t { Finished, Cancelled, PointBudget };

struct EngineStats {
  std::vector<DepthStats> depths;  // index: depth
  std::uint64_t plotting_nodes = 0;  // nodes at the plot depth that survived the exclusion test
  std::uint64_t pruned = 0;
  double seconds = 0;
  StopReason stopped = StopReason::Finished;
};

struct PointCloud {
  PointList points;  // in octree (Morton) order: the same for any number of threads
  EngineStats stats;
};

PointCloud generate(const SurfaceFunctions& surface, const EngineOptions& options);

}  // namespace isocloud::runtime
