#include "isocloud/runtime/octree_worker.h"

#include <algorithm>
#include <cmath>

namespace isocloud::runtime {

bool SharedRun::stopping() {
  if (stop.load(std::memory_order_relaxed)) return true;
  if (options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed)) halt(StopReason::Cancelled);
  return stop.load(std::memory_order_relaxed);
}

void SharedRun::halt(StopReason why) {
  std::lock_guard lock(mutex);
  if (stopped == StopReason::Finished) stopped = why;
  stop = true;
}

namespace {

Cell child_of(const Cell& parent, int c) {
  return {2 * parent[0] + (c & 1), 2 * parent[1] + ((c >> 1) & 1), 2 * parent[2] + ((c >> 2) & 1)};
}

}  // namespace

OctreeWorker::OctreeWorker(SharedRun& run)
    : run_(run), options_(run.options), surface_(run.surface), enclose_(surface_.make_enclosure()),
      plotter_(surface_, enclose_, options_),
      cell_size_(std::ldexp(std::max({options_.box.hi[0] - options_.box.lo[0], options_.box.hi[1] - options_.box.lo[1],
                                       options_.box.hi[2] - options_.box.lo[2]}),
                             -options_.depth)) {}

void OctreeWorker::run_task(const Cell& cell, int depth, TaskResult& out) { subdivide(cell, depth, out); }

void OctreeWorker::subdivide(const Cell& cell, int depth, TaskResult& out) {
  if (run_.stopping()) return;
  if (depth + 2 == options_.depth) {
    pending_.clear();
    plotter_.plot(cell, pending_, out.stats);
    emit_pending(out);
    return;
  }
  for (const Cell& child : surviving_children(cell, depth, out.stats)) subdivide(child, depth + 1, out);
}

std::vector<Cell> OctreeWorker::surviving_children(const Cell& cell, int depth, EngineStats& stats) {
  if (stats.depths.size() <= static_cast<std::size_t>(depth) + 1) stats.depths.resize(static_cast<std::size_t>(depth) + 2);
  ++stats.depths[static_cast<std::size_t>(depth)].nodes;
  stats.depths[static_cast<std::size_t>(depth) + 1].interval_evaluations += 8;
  for (int c = 0; c < 8; ++c) {
    const Cell child = child_of(cell, c);
    for (std::size_t a = 0; a < 3; ++a) boxes_[a][static_cast<std::size_t>(c)] = side(child[a], depth + 1, static_cast<int>(a));
  }
  enclose_(8, boxes_[0].data(), boxes_[1].data(), boxes_[2].data(), enclosures_.data());
  std::vector<Cell> kept;
  for (int c = 0; c < 8; ++c) {
    if (may_hold_surface(enclosures_[static_cast<std::size_t>(c)])) kept.push_back(child_of(cell, c));
  }
  return kept;
}

// The pending points become cloud points, with normals from one gradient batch.
void OctreeWorker::emit_pending(TaskResult& out) {
  std::size_t n = pending_.size();
  if (n == 0) return;
  const std::size_t before = run_.points.fetch_add(n, std::memory_order_relaxed);
  if (before + n > options_.max_points) {
    run_.halt(StopReason::PointBudget);
    n = before >= options_.max_points ? 0 : options_.max_points - before;
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t a = 0; a < 3; ++a) points_[a][i] = pending_[i].position[a];
  }
  surface_.gradient_batch(n, points_[0].data(), points_[1].data(), points_[2].data(), values_[0].data(),
                          values_[1].data(), values_[2].data(), values_[3].data());
  for (std::size_t i = 0; i < n; ++i) {
    const double g[3] = {values_[1][i], values_[2][i], values_[3][i]};
    const double length = std::hypot(g[0], g[1], g[2]);
    CloudPoint point{};
    point.flags = pending_[i].flags;
    point.depth = static_cast<std::uint8_t>(options_.depth);
    point.kind = ObjectKind::Surface;
    // Singular where the gradient predicts much less change across the node
    // than its corners show. One smooth sheet through the node keeps every
    // corner within sqrt(3)/2 node widths of it, so |grad| h >= 1.15 max|f|
    // to first order; below half that, f varies to second order, as at
    // self-intersections, rays and singular points.
    if (!(length * cell_size_ > 0.5 * pending_[i].corner_spread) || !std::isfinite(length)) point.flags |= Singular;
    for (std::size_t a = 0; a < 3; ++a) {
      point.position[a] = static_cast<float>(pending_[i].position[a]);
      point.normal[a] = length > 0 && std::isfinite(length) ? static_cast<float>(g[a] / length) : 0.0F;
    }
    out.points.push_back(point);
  }
}

// A side of a cell at `depth`: the same doubles as the plotting blocks'
// lattice (plot_block.cpp) for the same integer, so that the boxes of
// neighbouring cells share their faces exactly.
isocloud_interval OctreeWorker::side(std::int64_t i, int depth, int axis) const {
  const double lo = options_.box.lo[static_cast<std::size_t>(axis)];
  const double hi = options_.box.hi[static_cast<std::size_t>(axis)];
  const double scale = std::ldexp(1.0, -depth);  // exact, as is i * 2^-depth
  return isocloud_iv_make(lo + (hi - lo) * (static_cast<double>(i) * scale), lo + (hi - lo) * (static_cast<double>(i + 1) * scale));
}

}  // namespace isocloud::runtime
