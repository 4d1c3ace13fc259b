// The last two levels of the octree, settled together for one node two
// levels above the plot depth (a "block" of 4x4x4 plotting nodes), so that
// every call of a batch evaluator gets many elements: the paper's plotting
// nodes, point sampling and neighbour pruning (Section II; docs/algorithm.md).
// plot_block.cpp settles the nodes and makes their points; plot_quandaries.cpp
// searches and prunes the quandaries.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/large_allocator.h"
#include "isocloud/runtime/plotting_rules.h"
#include "quandary_search.h"
#include "set_exclusion.h"
#include "singular_points.h"

namespace isocloud::runtime {

// A render point waiting for its normal (computed later, in one batch) and,
// on a curve, for its projection.
struct PendingPoint {
  std::array<double, 3> position;
  std::uint8_t flags;
  std::array<double, max_set_functions> corner_spread;  // a curve's: max |f_i| over the plotting node's corners
  // Whether the point's node is in the NodeColumns beside the points (a
  // surface's sign-change node), for its centroid and the singular test's
  // first screen.
  bool node_in_columns;
};

// Default-initialised (LargeAllocator), so that a point is written once, in
// place (BlockPlotter::emit).
using PendingPoints = std::vector<PendingPoint, LargeAllocator<PendingPoint>>;

class BlockPlotter {
 public:
  // The most blocks of one call: their nodes' exclusion tests are gathered
  // into one batch, some sixty boxes rather than a block's eight or so, which
  // a vectorised kernel (a lane width of 8) ran at half its speed.
  static constexpr std::size_t blocks_at_a_time = 8;
  // The most render points of one block: one a plotting node.
  static constexpr std::size_t max_points_per_block = 64;

  BlockPlotter(const ImplicitSet& set, SetExclusion& exclusion, const EngineOptions& options);

  // Appends the render points of the plotting nodes that meet the region of
  // `count` (at most blocks_at_a_time) blocks at depth options.depth - 2,
  // block by block and each in Morton order, given whether each block's
  // children may hold the set and what their tests left (SetExclusion::test;
  // eight of each per block, in the blocks' order); and the nodes of those
  // with node_in_columns into `nodes`, at the points' indices (which must
  // stay below its capacity).
  void plot(const Cell* blocks, std::size_t count, const bool* parents_hold, const BoxForm* parent_forms,
            PendingPoints& out, NodeColumns& nodes, EngineStats& stats);

 private:
  // What is known of a plotting node (or of one in the shell of the block's
  // neighbours) holding the set.
  enum class Presence : std::uint8_t { Unknown, Absent, Present };
  static constexpr int side = 6;  // the block's 4 cells a side and a shell of one
  static constexpr std::size_t cells = side * side * side;

  // What the plotter knows of one block of a call. Sets of plotting nodes
  // are masks, bit u + 4 v + 16 w for node (u, v, w), so that the loops over
  // them visit only their members, without a branch per node.
  struct Block {
    Cell cell;
    // axis[a][i + 1]: the lattice coordinate i (from -1 to 5) of the block on axis a.
    std::array<std::array<double, side + 1>, 3> axis;
    std::uint8_t parents;  // bit p: whether child p of the block (Morton order) may hold the set
    // f_i at the 5x5x5 corners, padded to a multiple of 64 so that
    // sample_corners' loop is vectorised without a scalar tail (the padding
    // is never written, zero from blocks_{}, and its bits are never used).
    std::array<std::array<double, 128>, max_set_functions> lattice;
    // Of each plotting node (u + 4 v + 16 w): its corners' rules::sample_bits,
    // and'ed over the functions, so that changes_sign says every function does.
    std::array<std::uint8_t, 64> sampled;
    std::uint64_t present;  // the plotting nodes that hold the set, once settled
    // Pruning's view of the block and its shell, made when a node first
    // needs it (presence_view).
    std::array<Presence, cells> presence;
    bool presence_made;
  };

  static std::size_t at(int u, int v, int w) { return static_cast<std::size_t>((u + 1) + side * (v + 1) + side * side * (w + 1)); }
  // A plotting node's index in the block, u + 4 v + 16 w (its bit in a mask), and back.
  static int node_index(int u, int v, int w) { return u + 4 * v + 16 * w; }
  static std::array<int, 3> node_local(int node) { return {node & 3, (node >> 2) & 3, node >> 4}; }
  // A cell of block j of the call, for test_cells, and back.
  static std::size_t cell_of(std::size_t j, std::size_t cell) { return j * cells + cell; }
  static std::size_t block_of(std::size_t cell) { return cell / cells; }
  // The local (u, v, w) of a cell_of (or of a cell of one block), each from -1 to 4.
  static std::array<int, 3> local_of(std::size_t cell) {
    const auto n = static_cast<int>(cell % cells);
    return {n % side - 1, (n / side) % side - 1, n / (side * side) - 1};
  }
  std::size_t current() const { return static_cast<std::size_t>(b_ - blocks_.data()); }
  void start_block(const Cell& cell, const bool* parents_hold);
  void evaluate_lattice(EngineStats& stats);
  void sample_corners();
  // The block's plotting nodes whose sampled bits include all of `bits`.
  std::uint64_t sampled_with(std::uint8_t bits) const;
  rules::Corners corners(std::size_t function, int u, int v, int w) const;
  void settle_plotting_nodes(const BoxForm* parent_forms, EngineStats& stats);
  void plot_settled(PendingPoints& out, NodeColumns& nodes, EngineStats& stats);
  unsigned excluded_by_parent(const BoxForm& parent, int p) const;
  void search_quandaries(EngineStats& stats);
  void presence_view();
  bool held_across_upper_face(int u, int v, int w) const;
  void emit(int u, int v, int w, PendingPoints& out, NodeColumns& nodes, EngineStats& stats);
  bool make_point(int u, int v, int w, std::size_t index, PendingPoint& point, NodeColumns& nodes, EngineStats& stats);
  void place_at_centroids(PendingPoints& out, const NodeColumns& nodes, std::size_t first);
  bool keep_quandary(int u, int v, int w, PendingPoint& point, EngineStats& stats);
  bool pruned(int u, int v, int w, EngineStats& stats);
  bool excluded_below(int u, int v, int w, EngineStats& stats);
  void measure_closeness(std::size_t here, EngineStats& stats);
  // The exclusion test's verdicts on the given cells (cell_of) into verdicts_.
  void test_cells(const std::vector<std::size_t>& cells, EngineStats& stats);
  void set_box(std::size_t slot, const Block& block, int u, int v, int w);
  // The corners of local node (u, v, w) nearest to and farthest from the origin.
  std::array<double, 3> lo(int u, int v, int w) const {
    const auto& axis = b_->axis;
    return {axis[0][static_cast<std::size_t>(u + 1)], axis[1][static_cast<std::size_t>(v + 1)], axis[2][static_cast<std::size_t>(w + 1)]};
  }
  std::array<double, 3> hi(int u, int v, int w) const {
    const auto& axis = b_->axis;
    return {axis[0][static_cast<std::size_t>(u + 2)], axis[1][static_cast<std::size_t>(v + 2)], axis[2][static_cast<std::size_t>(w + 2)]};
  }

  const ImplicitSet& set_;
  SetExclusion& exclusion_;
  const EngineOptions& options_;
  int depth_;  // the plot depth
  double half_diagonal_;  // of a plotting node
  std::array<Block, blocks_at_a_time> blocks_{};
  Block* b_ = nullptr;  // the block being worked on, set by plot()
  std::array<std::size_t, 125> lattice_index_{};  // scratch: the corners evaluated
  std::array<double, cells> closeness_{};  // of the block being plotted, where measured
  std::array<bool, cells> closeness_measured_{};
  std::vector<std::size_t> cells_;  // scratch: cells to test (cell_of)
  std::vector<std::uint8_t> verdicts_;  // test_cells': whether each may hold the set
  std::array<std::array<isocloud_interval, SetExclusion::batch>, 3> boxes_{};
  std::array<bool, SetExclusion::batch> holds_{}, pole_{};
  // Whether some function may have a pole: then every plotting node is
  // tested, and one that may hold a pole holds no point (docs/algorithm.md).
  bool may_have_poles_;
  // The quandary search's nodes and results, and each plotting node's slot
  // in them (or none).
  QuandarySearch search_;
  std::array<QuandarySearch::Node, 64> quandaries_{};
  std::array<QuandarySearch::Result, 64> searched_{};
  std::array<std::uint8_t, 64> search_slot_{};
  static constexpr std::uint8_t not_searched = 0xff;
  // The centroids of the block's points (one a plotting node at most).
  // (edge_root_centroids writes to a multiple of column_lanes, which 64 is.)
  static_assert(max_points_per_block % rules::column_lanes == 0);
  std::array<std::array<double, max_points_per_block>, 3> centroids_{};
  std::array<std::array<double, cells>, 3> points_{};
  std::array<std::array<double, cells>, 4> values_{};  // f and its gradient
};

}  // namespace isocloud::runtime
