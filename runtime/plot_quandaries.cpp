// The block plotter's quandaries (docs/algorithm.md): plotting nodes that
// may hold the set without a sign change at their corners, searched for the
// surface, and kept or dropped by the paper's pruning (Section II-A).
#include "plot_block.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace isocloud::runtime {

namespace {

// The offsets of a cell's 26 neighbours in a cube of cells `side` a side
// (x fastest), in the order of n = du + 3 dv + 9 dw (each from 0 to 2), the
// cell itself left out.
constexpr std::array<std::ptrdiff_t, 26> neighbour_offsets(std::ptrdiff_t side) {
  std::array<std::ptrdiff_t, 26> offsets{};
  std::size_t k = 0;
  for (std::ptrdiff_t n = 0; n < 27; ++n) {
    if (n != 13) offsets[k++] = (n % 3 - 1) + side * ((n / 3) % 3 - 1) + side * side * (n / 9 - 1);
  }
  return offsets;
}

}  // namespace

// A surface's quandaries, searched for a point of the other sign, all of the
// block's in one call; not where f may have poles (there a change of sign
// may be a jump through infinity), nor without pruning, which keeps every
// quandary anyway, at its centre, as the paper's plain subdivision does.
void BlockPlotter::search_quandaries(EngineStats& stats) {
  search_slot_.fill(not_searched);
  if (set_.functions.size() != 1 || may_have_poles_ || !options_.prune) return;
  // Quandaries: no sign change of every function, though some corner is finite.
  const std::uint64_t quandaries = b_->present & ~sampled_with(rules::AtMostZero | rules::AtLeastZero) & sampled_with(rules::Finite);
  std::size_t n = 0;
  for (std::uint64_t rest = quandaries; rest != 0; rest &= rest - 1) {
    const int node = std::countr_zero(rest);
    const auto [u, v, w] = node_local(node);
    if ((options_.region || !options_.half_spaces.empty()) && !meets_region(options_, lo(u, v, w), hi(u, v, w))) continue;
    const rules::Corners corner = corners(0, u, v, w);
    QuandarySearch::Node& q = quandaries_[n];
    q.lo = lo(u, v, w);
    q.hi = hi(u, v, w);
    q.sign = (b_->sampled[static_cast<std::size_t>(node)] & rules::AtLeastZero) != 0 ? 1.0 : -1.0;
    q.nearest_value = INFINITY;
    for (std::size_t k = 0; k < 8; ++k) {
      if (!(std::fabs(corner[k]) < std::fabs(q.nearest_value))) continue;
      q.nearest_value = corner[k];
      for (std::size_t a = 0; a < 3; ++a) q.nearest[a] = ((k >> a) & 1) != 0 ? q.hi[a] : q.lo[a];
    }
    search_slot_[static_cast<std::size_t>(node)] = static_cast<std::uint8_t>(n++);
  }
  if (n > 0) stats.depths[static_cast<std::size_t>(depth_)].point_evaluations += search_.search(set_.functions[0], n, quandaries_.data(), searched_.data());
}

// The paper's quandary: no sign change, yet the test cannot exclude it. A
// surface's holds the surface where the search found the other sign; else,
// with pruning, it is dropped when its centre is distant from the surface to
// first order, when pruning says so, or when the test excludes all of its
// sub-nodes. A kept one's point is its centre.
bool BlockPlotter::keep_quandary(int u, int v, int w, PendingPoint& point, EngineStats& stats) {
  point.flags = Quandary;
  point.node_in_columns = false;
  const std::uint8_t slot = search_slot_[static_cast<std::size_t>(node_index(u, v, w))];
  const QuandarySearch::Result* searched = slot != not_searched ? &searched_[slot] : nullptr;
  if (searched != nullptr && searched->found) {
    ++stats.proven;
    point.position = searched->point;
    return true;
  }
  if (options_.prune) {
    if (searched != nullptr && distant(searched->centre_value, searched->centre_slope, half_diagonal_)) {
      ++stats.refuted;
      return false;
    }
    if (pruned(u, v, w, stats)) {
      ++stats.pruned;
      return false;
    }
    if (searched != nullptr && excluded_below(u, v, w, stats)) {
      ++stats.refuted;
      return false;
    }
  }
  if (set_.functions.size() == 2) point.corner_spread = {rules::corner_spread(corners(0, u, v, w)), rules::corner_spread(corners(1, u, v, w))};
  point.position = rules::node_centre(lo(u, v, w), hi(u, v, w));
  return true;
}

// Section II-A: a node is a false positive when three or more of its 26
// neighbours are closer to the set than it is and may hold the set.
bool BlockPlotter::pruned(int u, int v, int w, EngineStats& stats) {
  const std::size_t here = at(u, v, w);
  measure_closeness(here, stats);
  presence_view();
  const double own = closeness_[here];
  int present = 0;
  // Without branches (they mispredicted): every neighbour is written to
  // unknown, and only the closer unknown ones are counted.
  std::array<std::size_t, 26> unknown{};
  std::size_t unknowns = 0;
  static constexpr std::array<std::ptrdiff_t, 26> offsets = neighbour_offsets(side);
  for (std::ptrdiff_t offset : offsets) {
    const std::size_t other = here + static_cast<std::size_t>(offset);
    const bool closer = closeness_[other] < own;  // NaN is not closer
    present += closer & (b_->presence[other] == Presence::Present);
    unknown[unknowns] = other;
    unknowns += closer & (b_->presence[other] == Presence::Unknown);
  }
  if (!rules::false_positive(present) && rules::false_positive(present + static_cast<int>(unknowns))) {
    cells_.clear();
    for (std::size_t i = 0; i < unknowns; ++i) cells_.push_back(cell_of(current(), unknown[i]));
    test_cells(cells_, stats);
    for (std::size_t i = 0; i < cells_.size(); ++i) {
      b_->presence[cells_[i] % cells] = verdicts_[i] ? Presence::Present : Presence::Absent;
      present += verdicts_[i];
    }
  }
  return rules::false_positive(present);
}

// Pruning's view of the current block: its settled nodes, and its shell
// unknown until a test says.
void BlockPlotter::presence_view() {
  if (b_->presence_made) return;
  b_->presence_made = true;
  b_->presence.fill(Presence::Unknown);
  for (int n = 0; n < 64; ++n) {
    const auto [u, v, w] = node_local(n);
    b_->presence[at(u, v, w)] = ((b_->present >> n) & 1) != 0 ? Presence::Present : Presence::Absent;
  }
}

// How close the centres of cell `here` of the current block and of its 26
// neighbours are to the set (rules::set_closeness), for those not measured
// yet in the block: one batch per function. Each pruned node needs only
// those, a tenth of the block and its shell.
void BlockPlotter::measure_closeness(std::size_t here, EngineStats& stats) {
  static constexpr std::array<std::ptrdiff_t, 26> offsets = neighbour_offsets(side);
  std::array<std::size_t, 27> wanted{};
  std::size_t count = 0;
  const auto want = [&](std::size_t cell) {
    wanted[count] = cell;
    count += !closeness_measured_[cell];
    closeness_measured_[cell] = true;
  };
  want(here);
  for (std::ptrdiff_t offset : offsets) want(here + static_cast<std::size_t>(offset));
  if (count == 0) return;
  for (std::size_t i = 0; i < count; ++i) {
    const auto [u, v, w] = local_of(wanted[i]);
    const std::array<double, 3> centre = rules::node_centre(lo(u, v, w), hi(u, v, w));
    for (std::size_t a = 0; a < 3; ++a) points_[a][i] = centre[a];
  }
  const std::size_t functions = set_.functions.size();
  stats.depths[static_cast<std::size_t>(depth_)].point_evaluations += count * functions;
  for (std::size_t k = 0; k < functions; ++k) {
    const SurfaceFunctions& f = set_.functions[k];
    if (options_.closeness == Closeness::Value) {
      f.batch(count, points_[0].data(), points_[1].data(), points_[2].data(), values_[0].data());
    } else {
      f.gradient_batch(count, points_[0].data(), points_[1].data(), points_[2].data(), values_[0].data(), values_[1].data(),
                       values_[2].data(), values_[3].data());
    }
    // The set's closeness folded in function by function (rules::set_closeness).
    for (std::size_t i = 0; i < count; ++i) {
      const double length = options_.closeness == Closeness::Value ? 0 : std::hypot(values_[1][i], values_[2][i], values_[3][i]);
      const double c = rules::closeness(options_.closeness, values_[0][i], length);
      double& closeness = closeness_[wanted[i]];
      closeness = k == 0 ? c : rules::set_closeness(std::array<double, 2>{closeness, c});
    }
  }
}

// Whether the exclusion test excludes every sub-node two levels below the
// node (its eight children, then the children of those that survive):
// enclosures shrink with their boxes, so a quandary that holds no surface
// but that the test could not exclude, a near miss of f in a valley, often
// is there. Sound as the test is.
bool BlockPlotter::excluded_below(int u, int v, int w, EngineStats& stats) {
  const int local[3] = {u, v, w};
  std::array<std::int64_t, 3> node{};
  for (std::size_t a = 0; a < 3; ++a) node[a] = 4 * b_->cell[a] + local[a];
  for (int c = 0; c < 8; ++c) {
    for (std::size_t a = 0; a < 3; ++a) boxes_[a][static_cast<std::size_t>(c)] = rules::lattice_side(options_.box, a, 2 * node[a] + ((c >> a) & 1), depth_ + 1);
  }
  std::array<bool, 8> child_holds{};
  exclusion_.test(8, boxes_[0].data(), boxes_[1].data(), boxes_[2].data(), child_holds.data());
  std::size_t n = 0;
  for (int c = 0; c < 8; ++c) {
    if (!child_holds[static_cast<std::size_t>(c)]) continue;
    for (int g = 0; g < 8; ++g, ++n) {
      for (std::size_t a = 0; a < 3; ++a)
        boxes_[a][n] = rules::lattice_side(options_.box, a, 4 * node[a] + 2 * ((c >> a) & 1) + ((g >> a) & 1), depth_ + 2);
    }
  }
  exclusion_.test(n, boxes_[0].data(), boxes_[1].data(), boxes_[2].data(), holds_.data());
  stats.depths[static_cast<std::size_t>(depth_)].interval_evaluations += 8 + n;
  return std::none_of(holds_.begin(), holds_.begin() + static_cast<std::ptrdiff_t>(n), [](bool h) { return h; });
}

}  // namespace isocloud::runtime
