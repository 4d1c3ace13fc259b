#include "octree_worker.h"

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
    : run_(run), options_(run.options), set_(run.set), exclusion_(set_), plotter_(set_, exclusion_, options_),
      sides_{std::ldexp(options_.box.hi[0] - options_.box.lo[0], -options_.depth),
             std::ldexp(options_.box.hi[1] - options_.box.lo[1], -options_.depth),
             std::ldexp(options_.box.hi[2] - options_.box.lo[2], -options_.depth)},
      cell_size_(std::max({sides_[0], sides_[1], sides_[2]})), singular_points_(sides_) {}

void OctreeWorker::run_task(const Cell& cell, int depth, TaskResult& out) {
  pending_.clear();
  subdivide(cell, depth, out);
  emit_pending(out);
}

void OctreeWorker::subdivide(const Cell& cell, int depth, TaskResult& out) {
  if (run_.stopping()) return;
  if (depth == run_.kept_depth) out.kept.push_back(cell);
  if (depth + 2 == options_.depth) {
    plotter_.plot(cell, pending_, out.stats);
    if (set_.functions.size() == 2 || pending_.size() + 64 > normal_batch) emit_pending(out);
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
    for (std::size_t a = 0; a < 3; ++a) boxes_[a][static_cast<std::size_t>(c)] = rules::lattice_side(options_.box, a, child[a], depth + 1);
  }
  exclusion_.test(8, boxes_[0].data(), boxes_[1].data(), boxes_[2].data(), holds_.data());
  std::vector<Cell> kept;
  for (int c = 0; c < 8; ++c) {
    const Cell child = child_of(cell, c);
    if (holds_[static_cast<std::size_t>(c)] && in_region(child, depth + 1)) kept.push_back(child);
  }
  return kept;
}

bool OctreeWorker::in_region(const Cell& cell, int depth) const {
  if (!options_.region && options_.half_spaces.empty()) return true;
  std::array<double, 3> lo{}, hi{};
  for (std::size_t a = 0; a < 3; ++a) {
    const isocloud_interval s = rules::lattice_side(options_.box, a, cell[a], depth);
    lo[a] = s.lo;
    hi[a] = s.hi;
  }
  return meets_region(options_, lo, hi);
}

// The pending points become cloud points in the arena: a surface's with
// normals from one gradient batch, a curve's projected onto it first.
void OctreeWorker::emit_pending(TaskResult& out) {
  std::size_t n = pending_.size();
  if (n == 0) return;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t a = 0; a < 3; ++a) points_[a][i] = pending_[i].position[a];
  }
  const bool curve = set_.functions.size() == 2;
  if (curve) {
    n = reserve_points(project_onto_curve(out.stats));
  } else {
    n = reserve_points(n);
    auto& v = values_[0];
    set_.functions[0].get().gradient_batch(n, points_[0].data(), points_[1].data(), points_[2].data(), v[0].data(),
                                           v[1].data(), v[2].data(), v[3].data());
    for (std::size_t i = 0; i < n; ++i) {
      const PendingPoint& p = pending_[i];
      screen_[i] = !p.corners_known || singular_points_.corners_allow(p.position, v[0][i], {v[1][i], v[2][i], v[3][i]}, p.node);
    }
    out.stats.depths[static_cast<std::size_t>(options_.depth)].point_evaluations +=
        singular_points_.test(set_.functions[0], n, {points_[0].data(), points_[1].data(), points_[2].data()},
                              {v[0].data(), v[1].data(), v[2].data(), v[3].data()}, screen_.data(), singular_.data());
  }
  if (n == 0) {
    pending_.clear();
    return;
  }
  CloudPoint* to = arena_.room(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (curve) {
      curve_point(i, to[i]);
    } else {
      surface_point(i, to[i]);
    }
  }
  arena_.keep(n, out.points);
  pending_.clear();
}

// Projects the pending points onto the curve and keeps, in order, those that
// landed in their nodes; returns how many.
std::size_t OctreeWorker::project_onto_curve(EngineStats& stats) {
  const std::size_t n = pending_.size();
  stats.depths[static_cast<std::size_t>(options_.depth)].point_evaluations +=
      projector_.project(set_.functions[0], set_.functions[1], n, sides_, {points_[0].data(), points_[1].data(), points_[2].data()},
                         on_curve_.data());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!on_curve_[i]) continue;
    pending_[kept] = pending_[i];
    for (std::size_t a = 0; a < 3; ++a) pending_[kept].position[a] = points_[a][i];
    for (std::size_t k = 0; k < 2; ++k) {
      for (std::size_t v = 0; v < 4; ++v) values_[k][v][kept] = projector_.value(k)[v][i];
    }
    ++kept;
  }
  stats.off_curve += n - kept;
  return kept;
}

// Takes up to n points from the budget; stops the run if it is spent.
std::size_t OctreeWorker::reserve_points(std::size_t n) {
  const std::size_t before = run_.points.fetch_add(n, std::memory_order_relaxed);
  if (before + n <= options_.max_points) return n;
  run_.halt(StopReason::PointBudget);
  return before >= options_.max_points ? 0 : options_.max_points - before;
}

void OctreeWorker::surface_point(std::size_t i, CloudPoint& point) const {
  const auto& v = values_[0];
  const double g[3] = {v[1][i], v[2][i], v[3][i]};
  const double length = std::hypot(g[0], g[1], g[2]);
  point.flags = pending_[i].flags;
  point.depth = static_cast<std::uint8_t>(options_.depth);
  point.kind = set_.kind;
  point.object = set_.object;
  if (singular_[i]) point.flags |= Singular;
  for (std::size_t a = 0; a < 3; ++a) {
    point.position[a] = static_cast<float>(pending_[i].position[a]);
    point.normal[a] = length > 0 && std::isfinite(length) ? static_cast<float>(g[a] / length) : 0.0F;
  }
}

void OctreeWorker::curve_point(std::size_t i, CloudPoint& point) const {
  std::array<std::array<double, 3>, 2> g{};
  bool singular = false;
  for (std::size_t k = 0; k < 2; ++k) {
    g[k] = {values_[k][1][i], values_[k][2][i], values_[k][3][i]};
    singular = singular || rules::singular(std::hypot(g[k][0], g[k][1], g[k][2]), cell_size_, pending_[i].corner_spread[k]);
  }
  singular = singular || rules::nearly_parallel(g[0], g[1]);
  const std::array<double, 3> t = {g[0][1] * g[1][2] - g[0][2] * g[1][1], g[0][2] * g[1][0] - g[0][0] * g[1][2],
                                   g[0][0] * g[1][1] - g[0][1] * g[1][0]};
  const double length = std::hypot(t[0], t[1], t[2]);
  point.flags = static_cast<std::uint8_t>(pending_[i].flags | (singular ? Singular : 0));
  point.depth = static_cast<std::uint8_t>(options_.depth);
  point.kind = set_.kind;
  point.object = set_.object;
  for (std::size_t a = 0; a < 3; ++a) {
    point.position[a] = static_cast<float>(pending_[i].position[a]);
    point.normal[a] = singular ? 0.0F : static_cast<float>(t[a] / length);
  }
}

}  // namespace isocloud::runtime
