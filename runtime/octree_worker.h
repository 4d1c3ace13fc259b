// One thread's share of the subdivision that engine.cpp schedules: the
// exclusion test down the octree, the plotting nodes at the plot depth and
// the neighbour pruning of the paper's Section II (docs/algorithm.md).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <vector>

#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/plot_block.h"

namespace isocloud::runtime {

// What the threads of one run share: the surface, the options, the point
// budget and why the run stopped.
struct SharedRun {
  SharedRun(const SurfaceFunctions& s, const EngineOptions& o) : surface(s), options(o) {}
  const SurfaceFunctions& surface;
  const EngineOptions& options;
  std::atomic<std::size_t> points{0};
  std::atomic<bool> stop{false};
  StopReason stopped = StopReason::Finished;
  std::mutex mutex;  // for `stopped` and the progress callback

  bool stopping();
  void halt(StopReason why);
};

// The output of one depth-first task.
struct TaskResult {
  PointList points;
  EngineStats stats;
};

// Scratch memory and the exclusion test of one thread.
class OctreeWorker {
 public:
  explicit OctreeWorker(SharedRun& run);
  // plotter_ refers to enclose_: a copy would refer to the original's.
  OctreeWorker(const OctreeWorker&) = delete;
  OctreeWorker& operator=(const OctreeWorker&) = delete;

  // One depth-first task from a node at `depth` that may hold the surface.
  void run_task(const Cell& cell, int depth, TaskResult& out);

  // The children of a node (at least three levels above the plot depth)
  // that the exclusion test cannot exclude, in Morton order.
  std::vector<Cell> surviving_children(const Cell& cell, int depth, EngineStats& stats);

 private:
  void subdivide(const Cell& cell, int depth, TaskResult& out);
  void emit_pending(TaskResult& out);
  isocloud_interval side(std::int64_t i, int depth, int axis) const;

  SharedRun& run_;
  const EngineOptions& options_;
  const SurfaceFunctions& surface_;
  BoxEnclosure enclose_;
  BlockPlotter plotter_;
  double cell_size_;  // of a plotting node: its largest side
  std::vector<PendingPoint> pending_;
  std::array<std::array<isocloud_interval, 8>, 3> boxes_{};
  std::array<isocloud_interval, 8> enclosures_{};
  std::array<std::array<double, 64>, 3> points_{};
  std::array<std::array<double, 64>, 4> values_{};  // f and its gradient at points_
};

}  // namespace isocloud::runtime
