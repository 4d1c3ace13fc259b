// One thread's share of the subdivision that engine.cpp schedules: the
// exclusion test down the octree, the plotting nodes at the plot depth and
// the neighbour pruning of the paper's Section II (docs/algorithm.md).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <span>
#include <vector>

#include "isocloud/runtime/curve_projection.h"
#include "isocloud/runtime/engine.h"
#include "plot_block.h"
#include "point_arena.h"
#include "set_exclusion.h"
#include "singular_points.h"

namespace isocloud::runtime {

// What the threads of one run share: the set, the options, the point budget
// and why the run stopped.
struct SharedRun {
  SharedRun(const ImplicitSet& s, const EngineOptions& o) : set(s), options(o) {}
  const ImplicitSet& set;
  const EngineOptions& options;
  int kept_depth = 0;  // the level of the nodes the run keeps (KeptOctree)
  std::atomic<std::size_t> points{0};
  std::atomic<bool> stop{false};
  StopReason stopped = StopReason::Finished;
  std::mutex mutex;  // for `stopped` and the progress callback

  bool stopping();
  void halt(StopReason why);
};

// A node that may hold the set, with what its test left for its children.
struct TestedNode {
  Cell cell;
  BoxForm form;
};

// The output of one task.
struct TaskResult {
  std::vector<std::span<const CloudPoint>> points;  // in its worker's arena, in order, until copied into the cloud
  EngineStats stats;
  std::vector<Cell> kept;  // the nodes at the kept depth it subdivided, in Morton order
};

// Scratch memory and the exclusion test of one thread.
class OctreeWorker {
 public:
  explicit OctreeWorker(SharedRun& run);
  // plotter_ refers to exclusion_: a copy would refer to the original's.
  OctreeWorker(const OctreeWorker&) = delete;
  OctreeWorker& operator=(const OctreeWorker&) = delete;

  // One task: the subdivision below a node at `depth` (at most two above
  // the plot depth) that may hold the set and meets the region, depth-first
  // but for its last levels (levels_at_a_time).
  void run_task(const TestedNode& node, int depth, TaskResult& out);

  // The children of the nodes of a level (at least three above the plot
  // depth) that neither their parent's form nor their own test excludes and
  // that meet the region, in Morton order.
  std::vector<TestedNode> surviving_children(const std::vector<TestedNode>& level, int depth, EngineStats& stats);

  // Nodes at `depth` with what their tests leave for their children (none
  // is dropped), as from surviving_children: for a run resumed from them.
  std::vector<TestedNode> tested(const std::vector<Cell>& cells, int depth, EngineStats& stats);

  // Whether the node meets the run's region (true without one).
  bool in_region(const Cell& cell, int depth) const;

  // Writes the next task's points over the earlier tasks': the caller's
  // word that those are no longer read.
  void reuse_arena() { arena_.reuse(); }

 private:
  void subdivide(const TestedNode& node, int depth, TaskResult& out);
  void subdivide_by_levels(std::vector<TestedNode> level, int depth, TaskResult& out);
  void test_children_of(const std::vector<TestedNode>& level, int depth, EngineStats& stats);
  void test_gathered(std::size_t n, EngineStats& stats, int depth);
  void emit_pending(TaskResult& out);
  std::size_t project_onto_curve(EngineStats& stats);
  std::size_t reserve_points(std::size_t n);
  void surface_point(std::size_t i, CloudPoint& point) const;
  void curve_point(std::size_t i, CloudPoint& point) const;

  SharedRun& run_;
  // Copies, not references: the hot loops read them at every node, and the
  // caller's originals (on its stack) can share a cache line with what
  // another thread writes.
  const EngineOptions options_;
  const ImplicitSet set_;
  SetExclusion exclusion_;
  BlockPlotter plotter_;
  CurveProjector projector_;
  std::array<double, 3> sides_{};  // of a plotting node
  double cell_size_;               // of a plotting node: its largest side
  // A surface's pending points wait for their normals until this many
  // (less a plotter call's worth) have gathered, across blocks, so that the
  // gradient batch runs long; a curve's are projected block by block.
  static constexpr std::size_t normal_batch = 1024;
  using Column = std::array<double, normal_batch + 8>;  // a cache line over: see NodeColumns
  PendingPoints pending_;
  NodeColumns nodes_{};  // beside pending_: their nodes, for the singular test's first screen
  PointArena arena_;
  // The last levels above the plotting blocks are subdivided a level at a
  // time, from a node this many levels above them (so at most 512 blocks),
  // so that each batch of the exclusion test holds the children of many
  // nodes: those of one node that their parent's form leaves are a few, and
  // a batch of a few boxes costs a vectorised kernel as much as one of its
  // lanes' width.
  static constexpr int levels_at_a_time = 3;
  // test_children_of's verdicts and forms, 8 i + c for child c of node i,
  // and the boxes gathered for a batch, with their slots in those.
  std::vector<bool> child_holds_;
  std::vector<BoxForm> child_forms_;
  std::array<std::array<isocloud_interval, SetExclusion::batch>, 3> boxes_{};
  std::array<std::size_t, SetExclusion::batch> slot_{};
  std::array<bool, SetExclusion::batch> holds_{};
  std::array<BoxForm, SetExclusion::batch> forms_{};
  std::array<Column, 3> points_{};
  // Each function's value and gradient at points_ (one for a surface).
  std::array<std::array<Column, 4>, 2> values_{};
  std::array<bool, CurveProjector::capacity> on_curve_{};
  SingularPoints singular_points_;
  std::array<bool, normal_batch> screen_{}, singular_{}, allowed_{};
};

}  // namespace isocloud::runtime
