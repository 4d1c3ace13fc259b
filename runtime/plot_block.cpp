#include "isocloud/runtime/plot_block.h"

#include <algorithm>
#include <cmath>

namespace isocloud::runtime {

namespace {

bool changes_sign(const std::array<double, 8>& corner) {
  bool negative = false, positive = false;
  for (double v : corner) {
    negative = negative || v <= 0;
    positive = positive || v >= 0;
  }
  return negative && positive;
}

double spread(const std::array<double, 8>& corner) {
  double s = 0;
  for (double v : corner) s = std::max(s, std::fabs(v));
  return s;
}

// The local coordinates of child c of parent p, both in Morton order.
std::array<int, 3> plotting_node(int p, int c) {
  return {2 * (p & 1) + (c & 1), 2 * ((p >> 1) & 1) + ((c >> 1) & 1), 2 * (p >> 2) + (c >> 2)};
}

}  // namespace

BlockPlotter::BlockPlotter(const SurfaceFunctions& surface, BoxEnclosure& enclose, const EngineOptions& options)
    : surface_(surface), enclose_(enclose), options_(options), depth_(options.depth) {}

void BlockPlotter::plot(const Cell& block, std::vector<PendingPoint>& out, EngineStats& stats) {
  if (stats.depths.size() <= static_cast<std::size_t>(depth_)) stats.depths.resize(static_cast<std::size_t>(depth_) + 1);
  // The same double for the same lattice index in every block, so that
  // neighbouring blocks share their corners exactly.
  const double scale = std::ldexp(1.0, -depth_);
  for (std::size_t a = 0; a < 3; ++a) {
    const double lo = options_.box.lo[a], hi = options_.box.hi[a];
    for (int i = -1; i <= side - 1; ++i)
      axis_[a][static_cast<std::size_t>(i + 1)] = lo + (hi - lo) * (static_cast<double>(4 * block[a] + i) * scale);
  }
  if (surviving_parents(stats) == 0) return;
  evaluate_lattice(stats);
  settle_plotting_nodes(stats);
  for (int p = 0; p < 8; ++p) {
    if (!parent_holds_[static_cast<std::size_t>(p)]) continue;
    for (int c = 0; c < 8; ++c) {
      const auto [u, v, w] = plotting_node(p, c);
      if (presence_[at(u, v, w)] == Presence::Present) emit(u, v, w, out, stats);
    }
  }
}

// The exclusion test on the block's eight children.
std::size_t BlockPlotter::surviving_parents(EngineStats& stats) {
  ++stats.depths[static_cast<std::size_t>(depth_) - 2].nodes;
  stats.depths[static_cast<std::size_t>(depth_) - 1].interval_evaluations += 8;
  for (int p = 0; p < 8; ++p) set_box(static_cast<std::size_t>(p), 2 * (p & 1), 2 * ((p >> 1) & 1), 2 * (p >> 2), 2);
  enclose_(8, boxes_[0].data(), boxes_[1].data(), boxes_[2].data(), enclosures_.data());
  std::size_t survivors = 0;
  for (std::size_t p = 0; p < 8; ++p) {
    parent_holds_[p] = may_hold_surface(enclosures_[p]);
    survivors += parent_holds_[p];
  }
  stats.depths[static_cast<std::size_t>(depth_) - 1].nodes += survivors;
  return survivors;
}

// f at the 5x5x5 corners of the block's plotting nodes, in one batch.
void BlockPlotter::evaluate_lattice(EngineStats& stats) {
  for (std::size_t n = 0; n < 125; ++n) {
    points_[0][n] = axis_[0][n % 5 + 1];
    points_[1][n] = axis_[1][(n / 5) % 5 + 1];
    points_[2][n] = axis_[2][n / 25 + 1];
  }
  surface_.batch(125, points_[0].data(), points_[1].data(), points_[2].data(), lattice_.data());
  stats.depths[static_cast<std::size_t>(depth_)].point_evaluations += 125;
}

BlockPlotter::Corners BlockPlotter::corners(int u, int v, int w) const {
  Corners corner{};
  for (int k = 0; k < 8; ++k)
    corner[static_cast<std::size_t>(k)] = lattice_[static_cast<std::size_t>((u + (k & 1)) + 5 * (v + ((k >> 1) & 1)) + 25 * (w + (k >> 2)))];
  return corner;
}

// Whether each plotting node holds the surface: a sign change at its corners
// says yes, an excluded parent says no, and the exclusion test decides the
// rest, all in one batch. The shell around the block stays unknown.
void BlockPlotter::settle_plotting_nodes(EngineStats& stats) {
  presence_.fill(Presence::Unknown);
  closeness_measured_ = false;
  cells_.clear();
  for (int p = 0; p < 8; ++p) {
    for (int c = 0; c < 8; ++c) {
      const auto [u, v, w] = plotting_node(p, c);
      Presence& here = presence_[at(u, v, w)];
      if (!parent_holds_[static_cast<std::size_t>(p)]) {
        here = Presence::Absent;
      } else if (changes_sign(corners(u, v, w))) {
        here = Presence::Present;
      } else {
        cells_.push_back(at(u, v, w));
      }
    }
  }
  test_cells(cells_, stats);
}

void BlockPlotter::emit(int u, int v, int w, std::vector<PendingPoint>& out, EngineStats& stats) {
  ++stats.plotting_nodes;
  const Corners corner = corners(u, v, w);
  if (changes_sign(corner)) {
    out.push_back({render_point(u, v, w, corner), SignChange, spread(corner)});
  } else if (!options_.prune || !pruned(u, v, w, stats)) {
    // The paper's quandary: no sign change, yet the test cannot exclude it.
    // f does not cross zero there, so no normal is meaningful: singular.
    out.push_back({centre(u, v, w), static_cast<std::uint8_t>(Quandary | Singular), spread(corner)});
  } else {
    ++stats.pruned;
  }
}

// Section II-A: a node is a false positive when three or more of its 26
// neighbours are closer to the surface than it is and may hold the surface.
bool BlockPlotter::pruned(int u, int v, int w, EngineStats& stats) {
  measure_closeness(stats);
  const double own = closeness_[at(u, v, w)];
  int present = 0;
  cells_.clear();
  for (int n = 0; n < 27; ++n) {
    const std::size_t other = at(u + n % 3 - 1, v + (n / 3) % 3 - 1, w + n / 9 - 1);
    if (n == 13 || !(closeness_[other] < own)) continue;  // NaN is not closer
    if (presence_[other] == Presence::Unknown) cells_.push_back(other);
    present += presence_[other] == Presence::Present;
  }
  if (present < 3 && present + static_cast<int>(cells_.size()) >= 3) {
    test_cells(cells_, stats);
    for (std::size_t other : cells_) present += presence_[other] == Presence::Present;
  }
  return present >= 3;
}

// How close the centre of each node of the block and its shell is to the
// surface: |f| (the paper), or |f| / |grad f|, a first-order distance. One
// batch, the first time a node of the block needs pruning.
void BlockPlotter::measure_closeness(EngineStats& stats) {
  if (closeness_measured_) return;
  closeness_measured_ = true;
  constexpr std::size_t cells = side * side * side;
  for (std::size_t n = 0; n < cells; ++n) {
    const std::array<double, 3> c = centre(static_cast<int>(n % side) - 1, static_cast<int>((n / side) % side) - 1,
                                           static_cast<int>(n / (side * side)) - 1);
    for (std::size_t a = 0; a < 3; ++a) points_[a][n] = c[a];
  }
  stats.depths[static_cast<std::size_t>(depth_)].point_evaluations += cells;
  if (options_.closeness == Closeness::Value) {
    surface_.batch(cells, points_[0].data(), points_[1].data(), points_[2].data(), values_[0].data());
    for (std::size_t n = 0; n < cells; ++n) closeness_[n] = std::fabs(values_[0][n]);
    return;
  }
  surface_.gradient_batch(cells, points_[0].data(), points_[1].data(), points_[2].data(), values_[0].data(),
                          values_[1].data(), values_[2].data(), values_[3].data());
  for (std::size_t n = 0; n < cells; ++n)
    closeness_[n] = std::fabs(values_[0][n]) / std::hypot(values_[1][n], values_[2][n], values_[3][n]);
}

// The exclusion test on the given cells (indices from at()), batched.
void BlockPlotter::test_cells(const std::vector<std::size_t>& cells, EngineStats& stats) {
  stats.depths[static_cast<std::size_t>(depth_)].interval_evaluations += cells.size();
  for (std::size_t first = 0; first < cells.size(); first += boxes_[0].size()) {
    const std::size_t count = std::min(boxes_[0].size(), cells.size() - first);
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t n = cells[first + i];
      set_box(i, static_cast<int>(n % side) - 1, static_cast<int>((n / side) % side) - 1, static_cast<int>(n / (side * side)) - 1, 1);
    }
    enclose_(count, boxes_[0].data(), boxes_[1].data(), boxes_[2].data(), enclosures_.data());
    for (std::size_t i = 0; i < count; ++i)
      presence_[cells[first + i]] = may_hold_surface(enclosures_[i]) ? Presence::Present : Presence::Absent;
  }
}

// The box of `width` plotting nodes a side from local node (u, v, w).
void BlockPlotter::set_box(std::size_t slot, int u, int v, int w, int width) {
  const int lo[3] = {u, v, w};
  for (std::size_t a = 0; a < 3; ++a)
    boxes_[a][slot] = isocloud_iv_make(axis_[a][static_cast<std::size_t>(lo[a] + 1)], axis_[a][static_cast<std::size_t>(lo[a] + 1 + width)]);
}

std::array<double, 3> BlockPlotter::centre(int u, int v, int w) const {
  const int lo[3] = {u, v, w};
  std::array<double, 3> p{};
  for (std::size_t a = 0; a < 3; ++a)
    p[a] = 0.5 * (axis_[a][static_cast<std::size_t>(lo[a] + 1)] + axis_[a][static_cast<std::size_t>(lo[a] + 2)]);
  return p;
}

// The node centre, or the centroid of the polygon the surface cuts from the
// node: the mean of the roots on its edges, each found by linear
// interpolation between the corner values (Table I's "PC").
std::array<double, 3> BlockPlotter::render_point(int u, int v, int w, const Corners& corner) const {
  if (options_.render_point == RenderPoint::Center) return centre(u, v, w);
  const int lo[3] = {u, v, w};
  std::array<double, 3> sum{0, 0, 0};
  int roots = 0;
  for (int a = 0; a < 8; ++a) {
    for (int axis = 0; axis < 3; ++axis) {
      const int b = a | (1 << axis);
      if (b == a) continue;  // each edge once, from its lower corner
      const double fa = corner[static_cast<std::size_t>(a)], fb = corner[static_cast<std::size_t>(b)];
      if (!((fa <= 0 && fb >= 0) || (fa >= 0 && fb <= 0)) || fa == fb) continue;
      const double t = fa / (fa - fb);
      if (!std::isfinite(t)) continue;  // an infinite corner value (a pole on the corner)
      for (std::size_t k = 0; k < 3; ++k) {
        const auto& coordinate = axis_[k];
        const std::size_t i = static_cast<std::size_t>(lo[k] + ((a >> k) & 1) + 1);
        sum[k] += static_cast<int>(k) == axis ? coordinate[i] + t * (coordinate[i + 1] - coordinate[i]) : coordinate[i];
      }
      ++roots;
    }
  }
  if (roots == 0) return centre(u, v, w);
  for (double& s : sum) s /= roots;
  return sum;
}

}  // namespace isocloud::runtime
