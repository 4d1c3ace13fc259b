// The octree-and-prune engine of Balsys, Harbinson and Suffern (TVCG 2012,
// Section II; docs/algorithm.md): from an implicit set (a surface, or a curve
// where two surfaces meet) to a point cloud on it.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "isocloud/runtime/implicit_set.h"
#include "isocloud/runtime/large_allocator.h"
#include "isocloud/runtime/plotting_rules.h"
#include "isocloud/runtime/surface_functions.h"

namespace isocloud::runtime {

// The limits of a run, the same for every front end.
inline constexpr int min_plot_depth = 2;
inline constexpr int max_plot_depth = 16;
inline constexpr std::size_t default_point_budget = 50'000'000;
inline constexpr std::size_t max_point_budget = 2'000'000'000;

// A surface's render point in a node with a sign change (a curve's is always
// the node centre projected onto the curve).
enum class RenderPoint { Center, Centroid };

struct EngineOptions {
  Box box;
  int depth = 9;  // plot depth: the box is cut into 2^depth cells a side
  // Only nodes meeting the region (closed boxes) are subdivided and plotted.
  // The lattice stays the box's, and pruning looks at neighbours outside the
  // region as in a run over the whole box, so the points are exactly that
  // run's points in the plotting nodes meeting the region.
  std::optional<Box> region;
  // Further, only nodes meeting every one of these half-spaces: a view's
  // frustum, so that a viewer computes just what it can see; the points
  // there are again exactly the whole box's.
  std::vector<HalfSpace> half_spaces;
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
  SignChange = 1,  // every function changes sign at the plotting node's corners
  Quandary = 2,    // kept although some function does not change sign there (rays, cusps, isolated points)
  // No meaningful normal (tangent): a surface's point within a node diagonal
  // of a singular point of the surface (f = 0, grad f = 0), a curve's whose
  // gradients (nearly) vanish or are (nearly) parallel (docs/algorithm.md).
  Singular = 4,
};

struct CloudPoint {
  float position[3];
  float normal[3];  // surface: unit gradient; curve: unit tangent (grad f x grad g); 0 at singular points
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
  std::uint64_t excluded_by_parent = 0;    // boxes their parent's form excluded, untested (docs/algorithm.md)
  std::uint64_t point_evaluations = 0;
};

// Why a run ended.
enum class StopReason : std::uint8_t { Finished, Cancelled, PointBudget };

struct EngineStats {
  std::vector<DepthStats> depths;  // index: depth
  std::uint64_t plotting_nodes = 0;  // nodes at the plot depth that survived the exclusion test
  std::uint64_t pruned = 0;
  // Surfaces' quandaries in which the search found the other sign (kept,
  // with a point on the surface), and those dropped as distant from it to
  // first order or excluded over their sub-nodes.
  std::uint64_t proven = 0;
  std::uint64_t refuted = 0;
  // Surfaces' sign-change nodes whose zeros all lie on an upper face, held
  // by the node across it.
  std::uint64_t shared = 0;
  std::uint64_t off_curve = 0;  // curve plotting nodes dropped: their projection did not converge inside them
  double seconds = 0;
  StopReason stopped = StopReason::Finished;
};

using Cell = std::array<std::int64_t, 3>;  // integer coordinates of a node at a depth

// The octree a run made, to refine it later: the nodes at `depth` (four above
// the plot depth, or the root) that survived the exclusion test and meet the
// region, in Morton order. Complete only when the run finished.
struct KeptOctree {
  Box box;        // the lattice's box
  int depth = 0;  // of the cells
  std::vector<Cell> cells;
};

struct PointCloud {
  PointList points;  // in octree (Morton) order: the same for any number of threads
  EngineStats stats;
  KeptOctree octree;
};

// Whether the closed box [lo, hi] meets the run's region and half-spaces
// (each tested at the box's corner farthest along its normal).
bool meets_region(const EngineOptions& options, const std::array<double, 3>& lo, const std::array<double, 3>& hi);

// Throws std::invalid_argument for an invalid set or options.
PointCloud generate(const ImplicitSet& set, const EngineOptions& options);
// The set of one surface, with object 0.
PointCloud generate(const SurfaceFunctions& surface, const EngineOptions& options);

// Continues a run from its kept octree at a greater plot depth, on
// deeper.region if given, without testing the levels above the kept cells
// again: the points are exactly those of generate(set, deeper) (given a
// region within the one of the run that kept the octree). The set and
// the box must be those of the run that kept the octree; throws
// std::invalid_argument if the box differs or deeper.depth < octree.depth + 2.
PointCloud resume(const ImplicitSet& set, const KeptOctree& octree, const EngineOptions& deeper);

}  // namespace isocloud::runtime
