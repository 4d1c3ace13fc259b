// The edge-root centroids of a batch of nodes, out of line: compiled for the
// library's target, whose vectors a program including plotting_rules.h
// need not share.
#include "isocloud/runtime/plotting_rules.h"

#include <cstring>

#include "lanes.h"

namespace isocloud::runtime::rules {

namespace {

// The twelve edges as (lower corner, axis), each once from its lower corner,
// in the order of the centroid's sums.
constexpr std::array<std::array<int, 2>, 12> node_edges = {
    {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 0}, {2, 2}, {3, 2}, {4, 0}, {4, 1}, {5, 1}, {6, 0}}};

using NodeLanes = lanes::Native;
static_assert(column_lanes % lanes::native == 0);

}  // namespace

// Without branches on the corner signs, which a plotting node's corners make
// unpredictable: every edge's root is computed, and an edge without one adds
// +0.0, which leaves the sum (never -0.0, since it starts at +0.0) as it was.
void edge_root_centroids(std::size_t n, const CentroidColumns& c) {
  for (std::size_t i = 0; i < n; i += lanes::native) {
    std::array<NodeLanes, 3> sum{}, lo{}, hi{};
    for (std::size_t k = 0; k < 3; ++k) {
      lo[k] = lanes::load<NodeLanes>(c.lo[k] + i);
      hi[k] = lanes::load<NodeLanes>(c.hi[k] + i);
    }
    NodeLanes roots{};
    // Unrolled, so that each edge's corners and axis are constants.
#pragma GCC unroll 12
    for (const auto& [a, axis] : node_edges) {
      const NodeLanes fa = lanes::load<NodeLanes>(c.corner[static_cast<std::size_t>(a)] + i);
      const NodeLanes fb = lanes::load<NodeLanes>(c.corner[static_cast<std::size_t>(a | (1 << axis))] + i);
      const NodeLanes t = (0.5 * fa) / (0.5 * fa - 0.5 * fb);  // halved, so that fa - fb cannot overflow
      // A root where the values are finite, of opposite signs (or one zero)
      // and differ, and t is finite (not both halves underflowed to 0).
      const auto opposite = ((fa <= 0) & (fb >= 0)) | ((fa >= 0) & (fb <= 0));
      const auto root = opposite & (fa != fb) & lanes::finite(fa) & lanes::finite(fb) & lanes::finite(t);
      for (std::size_t k = 0; k < 3; ++k) {
        const NodeLanes from = ((a >> k) & 1) != 0 ? hi[k] : lo[k];
        const NodeLanes at = static_cast<int>(k) == axis ? from + t * (hi[k] - from) : from;
        sum[k] += lanes::choose(root, at, NodeLanes{});
      }
      roots += lanes::choose(root, NodeLanes{} + 1.0, NodeLanes{});
    }
    const auto none = roots == 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const NodeLanes centre = 0.5 * (lo[k] + hi[k]), mean = sum[k] / roots;
      const NodeLanes chosen = lanes::choose(none, centre, mean);
      std::memcpy(c.centroid[k] + i, &chosen, sizeof chosen);
    }
  }
}

}  // namespace isocloud::runtime::rules
