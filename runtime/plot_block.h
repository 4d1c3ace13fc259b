// The last two levels of the octree, settled together for one node two
// levels above the plot depth (a "block" of 4x4x4 plotting nodes), so that
// every call of a batch evaluator gets many elements: the paper's plotting
// nodes, point sampling and neighbour pruning (Section II; docs/algorithm.md).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "isocloud/runtime/engine.h"

namespace isocloud::runtime {

using Cell = std::array<std::int64_t, 3>;  // integer coordinates at a depth

// A render point waiting for its normal (computed later, in one batch).
struct PendingPoint {
  std::array<double, 3> position;
  std::uint8_t flags;
  double corner_spread;  // max |f| over the plotting node's corners
};

class BlockPlotter {
 public:
  BlockPlotter(const SurfaceFunctions& surface, BoxEnclosure& enclose, const EngineOptions& options);

  // Appends the render points of the block at depth options.depth - 2, in
  // Morton order.
  void plot(const Cell& block, std::vector<PendingPoint>& out, EngineStats& stats);

 private:
  // What is known of a plotting node (or of one in the shell of the block's
  // neighbours) holding the surface.
  enum class Presence : std::uint8_t { Unknown, Absent, Present };
  using Corners = std::array<double, 8>;
  static constexpr int side = 6;  // the block's 4 cells a side and a shell of one

  static std::size_t at(int u, int v, int w) { return static_cast<std::size_t>((u + 1) + side * (v + 1) + side * side * (w + 1)); }
  std::size_t surviving_parents(EngineStats& stats);
  void evaluate_lattice(EngineStats& stats);
  Corners corners(int u, int v, int w) const;
  void settle_plotting_nodes(EngineStats& stats);
  void emit(int u, int v, int w, std::vector<PendingPoint>& out, EngineStats& stats);
  bool pruned(int u, int v, int w, EngineStats& stats);
  void measure_closeness(EngineStats& stats);
  void test_cells(const std::vector<std::size_t>& cells, EngineStats& stats);
  void set_box(std::size_t slot, int u, int v, int w, int width);
  std::array<double, 3> centre(int u, int v, int w) const;
  std::array<double, 3> render_point(int u, int v, int w, const Corners& corner) const;

  const SurfaceFunctions& surface_;
  BoxEnclosure& enclose_;
  const EngineOptions& options_;
  int depth_;  // the plot depth
  // axis_[a][i + 1]: the lattice coordinate i (from -1 to 5) of the block on axis a.
  std::array<std::array<double, side + 1>, 3> axis_{};
  std::array<bool, 8> parent_holds_{};
  std::array<double, 125> lattice_{};  // f at the 5x5x5 corners
  std::array<Presence, side * side * side> presence_{};
  std::array<double, side * side * side> closeness_{};
  bool closeness_measured_ = false;
  std::vector<std::size_t> cells_;  // scratch: cells to test
  std::array<std::array<isocloud_interval, 64>, 3> boxes_{};
  std::array<isocloud_interval, 64> enclosures_{};
  std::array<std::array<double, side * side * side>, 3> points_{};
  std::array<std::array<double, side * side * side>, 4> values_{};  // f and its gradient
};

}  // namespace isocloud::runtime
