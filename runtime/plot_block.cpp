#include "plot_block.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace isocloud::runtime {

namespace {

// The local coordinates of child c of parent p, both in Morton order.
constexpr std::array<int, 3> plotting_node(int p, int c) {
  return {2 * (p & 1) + (c & 1), 2 * ((p >> 1) & 1) + ((c >> 1) & 1), 2 * (p >> 2) + (c >> 2)};
}

// A mask of plotting nodes has bit u + 4 v + 16 w for node (u, v, w). The
// children of parent p are the bits from first_child(p) at offsets 0, 1, 4,
// 5, 16, 17, 20 and 21, children 0 to 7 in Morton order.
constexpr int first_child(int p) { return 2 * (p & 1) + 8 * ((p >> 1) & 1) + 32 * (p >> 2); }
constexpr std::uint64_t children_of(int p) { return std::uint64_t{0x330033} << first_child(p); }
// Bit c: whether child c of parent p is in `nodes`.
constexpr unsigned children_in(std::uint64_t nodes, int p) {
  const std::uint64_t x = nodes >> first_child(p);
  return static_cast<unsigned>((x & 0x3) | ((x >> 2) & 0xc) | ((x >> 12) & 0x30) | ((x >> 14) & 0xc0));
}

// Bit i: whether byte i of `word` has every bit of `bits`, eight bytes at
// once. A byte of `missing` is zero exactly when none is missing; adding
// 0x7f to its low bits sets its high bit unless it is zero, without a carry
// into the next byte. The multiplication moves bit 8 i to bit 56 + i, and
// no two of its partial products meet, so nothing carries.
constexpr unsigned bytes_with(std::uint64_t word, std::uint8_t bits) {
  constexpr std::uint64_t ones = 0x0101010101010101, low = 0x7f7f7f7f7f7f7f7f;
  const std::uint64_t missing = ~word & (ones * bits);
  const std::uint64_t none_missing = ~(((missing & low) + low) | missing | low);
  return static_cast<unsigned>(((none_missing >> 7) * 0x0102040810204080) >> 56);
}

constexpr bool masks_agree() {
  for (int p = 0; p < 8; ++p) {
    if (children_in(children_of(p), p) != 0xff || children_in(~children_of(p), p) != 0) return false;
    for (int c = 0; c < 8; ++c) {
      const auto [u, v, w] = plotting_node(p, c);
      if (children_in(std::uint64_t{1} << (u + 4 * v + 16 * w), p) != 1U << c) return false;
    }
  }
  return bytes_with(0x0003020301ff0700, 3) == 0x56 && bytes_with(0x7f80, 0x80) == 0x01 && bytes_with(0, 0) == 0xff &&
         bytes_with(~std::uint64_t{0}, 0x8c) == 0xff;
}
static_assert(masks_agree());
static_assert(std::endian::native == std::endian::little, "node masks read the sampled bytes as little-endian words");

}  // namespace

BlockPlotter::BlockPlotter(const ImplicitSet& set, SetExclusion& exclusion, const EngineOptions& options)
    : set_(set), exclusion_(exclusion), options_(options), depth_(options.depth),
      half_diagonal_(0.5 * std::ldexp(std::hypot(options.box.hi[0] - options.box.lo[0], options.box.hi[1] - options.box.lo[1],
                                                  options.box.hi[2] - options.box.lo[2]),
                                       -options.depth)),
      may_have_poles_(std::any_of(set.functions.begin(), set.functions.end(),
                                  [](const SurfaceFunctions& f) { return f.may_have_poles; })) {}

void BlockPlotter::plot(const Cell* blocks, std::size_t count, const bool* parents_hold, const BoxForm* parent_forms,
                        PendingPoints& out, NodeColumns& nodes, EngineStats& stats) {
  if (count > blocks_at_a_time) throw std::logic_error("BlockPlotter::plot: more blocks than it holds");
  if (stats.depths.size() <= static_cast<std::size_t>(depth_)) stats.depths.resize(static_cast<std::size_t>(depth_) + 1);
  cells_.clear();
  for (std::size_t j = 0; j < count; ++j) {
    b_ = &blocks_[j];
    start_block(blocks[j], parents_hold + 8 * j);
    stats.depths[static_cast<std::size_t>(depth_) - 1].nodes += static_cast<std::size_t>(std::popcount(b_->parents));
    if (b_->parents == 0) continue;
    evaluate_lattice(stats);
    sample_corners();
    settle_plotting_nodes(parent_forms + 8 * j, stats);
  }
  test_cells(cells_, stats);
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const auto [u, v, w] = local_of(cells_[i]);
    blocks_[block_of(cells_[i])].present |= static_cast<std::uint64_t>(verdicts_[i]) << node_index(u, v, w);
  }
  for (std::size_t j = 0; j < count; ++j) {
    b_ = &blocks_[j];
    if (b_->parents != 0) plot_settled(out, nodes, stats);
  }
}

void BlockPlotter::start_block(const Cell& cell, const bool* parents_hold) {
  b_->cell = cell;
  for (std::size_t a = 0; a < 3; ++a) {
    for (int i = -1; i <= side - 1; ++i)
      b_->axis[a][static_cast<std::size_t>(i + 1)] =
          rules::lattice_coordinate(options_.box.lo[a], options_.box.hi[a], 4 * cell[a] + i, depth_);
  }
  b_->parents = 0;
  for (int p = 0; p < 8; ++p) b_->parents = static_cast<std::uint8_t>(b_->parents | parents_hold[p] << p);
}

// The points of the current block, whose plotting nodes are settled.
void BlockPlotter::plot_settled(PendingPoints& out, NodeColumns& nodes, EngineStats& stats) {
  closeness_measured_.fill(false);
  search_quandaries(stats);
  const std::size_t first = out.size();
  for (int p = 0; p < 8; ++p) {
    for (unsigned present = children_in(b_->present, p); present != 0; present &= present - 1) {
      const auto [u, v, w] = plotting_node(p, std::countr_zero(present));
      if ((options_.region || !options_.half_spaces.empty()) && !meets_region(options_, lo(u, v, w), hi(u, v, w))) continue;
      emit(u, v, w, out, nodes, stats);
    }
  }
  place_at_centroids(out, nodes, first);
}

// A surface's sign-change points of the block (out[first] on), moved from
// their nodes' centres to the centroids of their edge roots: one batch over
// the block's points, their nodes read from the node columns (there the
// other points' hold older nodes, whose centroids are not used).
void BlockPlotter::place_at_centroids(PendingPoints& out, const NodeColumns& nodes, std::size_t first) {
  static_assert(std::tuple_size_v<NodeColumns::Column> >= NodeColumns::capacity + rules::column_lanes - 1);
  const std::size_t n = out.size() - first;
  if (n == 0 || set_.functions.size() != 1 || options_.render_point != RenderPoint::Centroid) return;
  rules::CentroidColumns c{};
  for (std::size_t a = 0; a < 3; ++a) {
    c.lo[a] = &nodes.lo[a][first];
    c.hi[a] = &nodes.hi[a][first];
    c.centroid[a] = centroids_[a].data();
  }
  for (std::size_t k = 0; k < 8; ++k) c.corner[k] = &nodes.value[k][first];
  rules::edge_root_centroids(n, c);
  for (std::size_t i = 0; i < n; ++i) {
    if (!out[first + i].node_in_columns) continue;
    for (std::size_t a = 0; a < 3; ++a) out[first + i].position[a] = centroids_[a][i];
  }
}

// Each f_i at the corners of the block's plotting nodes whose parents
// survived (of the 5x5x5 lattice, the others are never read), in one batch.
void BlockPlotter::evaluate_lattice(EngineStats& stats) {
  // needed[w][v]: a bit per u. A surviving parent's corners are three rows
  // of three on each of three planes.
  std::array<std::array<std::uint8_t, 5>, 5> needed{};
  for (std::size_t p = 0; p < 8; ++p) {
    if (((b_->parents >> p) & 1) == 0) continue;
    const std::size_t u = 2 * (p & 1), v = 2 * ((p >> 1) & 1), w = 2 * (p >> 2);
    for (std::size_t dw = 0; dw < 3; ++dw) {
      for (std::size_t dv = 0; dv < 3; ++dv) needed[w + dw][v + dv] = static_cast<std::uint8_t>(needed[w + dw][v + dv] | (7U << u));
    }
  }
  std::size_t n = 0;
  for (std::size_t w = 0; w < 5; ++w) {
    for (std::size_t v = 0; v < 5; ++v) {
      for (std::size_t u = 0; u < 5; ++u) {
        if (((needed[w][v] >> u) & 1) == 0) continue;
        lattice_index_[n] = u + 5 * v + 25 * w;
        points_[0][n] = b_->axis[0][u + 1];
        points_[1][n] = b_->axis[1][v + 1];
        points_[2][n] = b_->axis[2][w + 1];
        ++n;
      }
    }
  }
  for (std::size_t k = 0; k < set_.functions.size(); ++k) {
    set_.functions[k].get().batch(n, points_[0].data(), points_[1].data(), points_[2].data(), values_[0].data());
    for (std::size_t j = 0; j < n; ++j) b_->lattice[k][lattice_index_[j]] = values_[0][j];
  }
  stats.depths[static_cast<std::size_t>(depth_)].point_evaluations += n * set_.functions.size();
}

// Point sampling for all 64 plotting nodes at once: each corner's bits are
// found once, and a node's are its eight corners' or'ed, an axis at a time,
// four nodes of a row in the bytes of a word.
void BlockPlotter::sample_corners() {
  std::array<std::uint32_t, 16> rows;  // row v + 4 w: its nodes' bits, byte u
  rows.fill(~std::uint32_t{0});
  std::array<std::uint8_t, 128> bits{};
  for (std::size_t k = 0; k < set_.functions.size(); ++k) {
    for (std::size_t n = 0; n < bits.size(); ++n) bits[n] = rules::sample_bits(b_->lattice[k][n]);
    std::array<std::uint32_t, 25> along_u{};  // lattice row v + 5 w: corners u and u + 1
    for (std::size_t r = 0; r < 25; ++r) {
      std::uint32_t first = 0, second = 0;
      std::memcpy(&first, &bits[5 * r], 4);
      std::memcpy(&second, &bits[5 * r + 1], 4);
      along_u[r] = first | second;
    }
    std::array<std::uint32_t, 20> along_v{};  // v + 4 w: lattice rows v and v + 1
    for (std::size_t w = 0; w < 5; ++w) {
      for (std::size_t v = 0; v < 4; ++v) along_v[v + 4 * w] = along_u[v + 5 * w] | along_u[v + 1 + 5 * w];
    }
    for (std::size_t r = 0; r < 16; ++r) rows[r] &= along_v[r] | along_v[r + 4];
  }
  std::memcpy(b_->sampled.data(), rows.data(), sizeof rows);
}

std::uint64_t BlockPlotter::sampled_with(std::uint8_t bits) const {
  std::uint64_t nodes = 0;
  for (std::size_t word = 0; word < 8; ++word) {
    std::uint64_t eight = 0;
    std::memcpy(&eight, &b_->sampled[8 * word], 8);
    nodes |= static_cast<std::uint64_t>(bytes_with(eight, bits)) << (8 * word);
  }
  return nodes;
}

// Written out: a loop over the corners' offsets was vectorised into lanes
// that were then moved out one by one.
rules::Corners BlockPlotter::corners(std::size_t function, int u, int v, int w) const {
  const double* c = &b_->lattice[function][static_cast<std::size_t>(u + 5 * v + 25 * w)];
  return {c[0], c[1], c[5], c[6], c[25], c[26], c[30], c[31]};
}

// Whether each plotting node holds the set: a sign change of every function
// at its corners says yes (where f may have poles, unless the exclusion test
// finds one), an excluded parent says no, and so does the parent's form where
// it excludes the node (SetExclusion::children_excluded); the exclusion test
// decides the rest, gathered into cells_ for one batch over the call's
// blocks. The shell around the block stays unknown.
void BlockPlotter::settle_plotting_nodes(const BoxForm* parent_forms, EngineStats& stats) {
  std::uint64_t held = 0;  // the children of the parents that may hold the set
  for (int p = 0; p < 8; ++p) held |= ((b_->parents >> p) & 1) != 0 ? children_of(p) : 0;
  b_->present = may_have_poles_ ? 0 : held & sampled_with(rules::AtMostZero | rules::AtLeastZero);
  b_->presence_made = false;
  const std::uint64_t open = held & ~b_->present;
  for (int p = 0; p < 8; ++p) {
    const unsigned children = children_in(open, p);
    if (children == 0) continue;
    const unsigned excluded = children & excluded_by_parent(parent_forms[static_cast<std::size_t>(p)], p);
    stats.depths[static_cast<std::size_t>(depth_)].excluded_by_parent += static_cast<std::uint64_t>(std::popcount(excluded));
    for (unsigned rest = children & ~excluded; rest != 0; rest &= rest - 1) {
      const auto [u, v, w] = plotting_node(p, std::countr_zero(rest));
      cells_.push_back(cell_of(current(), at(u, v, w)));
    }
  }
}

// Which children of surviving parent p its form excludes, a bit each.
unsigned BlockPlotter::excluded_by_parent(const BoxForm& parent, int p) const {
  SetExclusion::Halves halves{};
  for (std::size_t a = 0; a < 3; ++a) {
    const std::size_t first = 2 * ((static_cast<std::size_t>(p) >> a) & 1);
    for (std::size_t h = 0; h < 2; ++h) halves[a][h] = isocloud_iv_make(b_->axis[a][first + h + 1], b_->axis[a][first + h + 2]);
  }
  return SetExclusion::children_excluded(parent, set_.functions.size(), halves);
}

// Whether a surface's node with a sign change only touches one of its upper
// faces, which the node across holds (rules::zeros_on_upper_faces); at the
// box's upper faces there is no node across.
bool BlockPlotter::held_across_upper_face(int u, int v, int w) const {
  const unsigned axes = rules::zeros_on_upper_faces(corners(0, u, v, w));
  const int local[3] = {u, v, w};
  const std::int64_t last = (std::int64_t{1} << depth_) - 1;
  for (std::size_t a = 0; a < 3; ++a) {
    if (((axes >> a) & 1) != 0 && 4 * b_->cell[a] + local[a] < last) return true;
  }
  return false;
}

// The point is written in place: one built on the stack and copied in was
// read back by wide loads from the narrow stores that wrote it (a
// store-forwarding stall, half of this function's time).
void BlockPlotter::emit(int u, int v, int w, PendingPoints& out, NodeColumns& nodes, EngineStats& stats) {
  ++stats.plotting_nodes;
  PendingPoint& point = out.emplace_back();
  if (!make_point(u, v, w, out.size() - 1, point, nodes, stats)) out.pop_back();
}

// Sets every field of the point of plotting node (u, v, w), out[index], or
// says that the node holds none.
bool BlockPlotter::make_point(int u, int v, int w, std::size_t index, PendingPoint& point, NodeColumns& nodes, EngineStats& stats) {
  const std::uint8_t sampled = b_->sampled[static_cast<std::size_t>(node_index(u, v, w))];
  point.corner_spread = {};
  const bool surface = set_.functions.size() == 1;
  if (rules::changes_sign(sampled)) {
    if (surface && (sampled & rules::Zero) != 0 && held_across_upper_face(u, v, w)) {
      ++stats.shared;
      return false;
    }
    const rules::Corners first = corners(0, u, v, w);
    // Read once: the point's fields are doubles too, which may alias the axes.
    const std::array<double, 3> l = lo(u, v, w), h = hi(u, v, w);
    // A curve's singular rule reads its functions' corner spreads.
    if (!surface) point.corner_spread = {rules::corner_spread(first), rules::corner_spread(corners(1, u, v, w))};
    // A curve's render point starts at the centre, to be projected onto
    // it; a surface's moves to the centroid in place_at_centroids.
    point.position = rules::node_centre(l, h);
    point.flags = SignChange;
    point.node_in_columns = surface;
    if (surface) {
      if (index >= NodeColumns::capacity) throw std::logic_error("BlockPlotter: more points than the node columns hold");
      for (std::size_t a = 0; a < 3; ++a) {
        nodes.lo[a][index] = l[a];
        nodes.hi[a][index] = h[a];
      }
      for (std::size_t k = 0; k < 8; ++k) nodes.value[k][index] = first[k];
    }
    return true;
  }
  if ((sampled & rules::Finite) == 0) {
    // No finite value at any corner (f overflows there, or has a pole):
    // nothing says where in the node a zero would be, so it holds no point.
    ++stats.pruned;
    return false;
  }
  return keep_quandary(u, v, w, point, stats);
}

// The exclusion test on the given cells (cell_of), batched. Where f may
// have poles, an enclosure unbounded both ways may be one: a sign change
// there may be a jump through infinity, not a zero, and the node is dropped.
void BlockPlotter::test_cells(const std::vector<std::size_t>& cells_to_test, EngineStats& stats) {
  stats.depths[static_cast<std::size_t>(depth_)].interval_evaluations += cells_to_test.size();
  verdicts_.resize(cells_to_test.size());
  for (std::size_t first = 0; first < cells_to_test.size(); first += SetExclusion::batch) {
    const std::size_t count = std::min(SetExclusion::batch, cells_to_test.size() - first);
    for (std::size_t i = 0; i < count; ++i) {
      const auto [u, v, w] = local_of(cells_to_test[first + i]);
      set_box(i, blocks_[block_of(cells_to_test[first + i])], u, v, w);
    }
    exclusion_.test(count, boxes_[0].data(), boxes_[1].data(), boxes_[2].data(), holds_.data(), pole_.data());
    for (std::size_t i = 0; i < count; ++i) verdicts_[first + i] = holds_[i] && !(may_have_poles_ && pole_[i]);
  }
}

// The box of local plotting node (u, v, w) of `block`.
void BlockPlotter::set_box(std::size_t slot, const Block& block, int u, int v, int w) {
  const int from[3] = {u, v, w};
  for (std::size_t a = 0; a < 3; ++a)
    boxes_[a][slot] = isocloud_iv_make(block.axis[a][static_cast<std::size_t>(from[a] + 1)], block.axis[a][static_cast<std::size_t>(from[a] + 2)]);
}

}  // namespace isocloud::runtime
