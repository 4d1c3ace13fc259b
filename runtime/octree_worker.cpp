#include "octree_worker.h"

#include <algorithm>
#include <bit>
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

void OctreeWorker::run_task(const TestedNode& node, int depth, TaskResult& out) {
  pending_.clear();
  subdivide(node, depth, out);
  emit_pending(out);
}

void OctreeWorker::subdivide(const TestedNode& node, int depth, TaskResult& out) {
  if (run_.stopping()) return;
  if (depth + 2 + levels_at_a_time >= options_.depth) return subdivide_by_levels({node}, depth, out);
  if (depth == run_.kept_depth) out.kept.push_back(node.cell);
  for (const TestedNode& child : surviving_children({node}, depth, out.stats)) subdivide(child, depth + 1, out);
}

// Breadth-first from `level` (nodes at `depth`) to the plotting blocks, in
// Morton order as depth-first would go; then each block is plotted, the
// children of all of them tested first.
void OctreeWorker::subdivide_by_levels(std::vector<TestedNode> level, int depth, TaskResult& out) {
  for (;; ++depth) {
    if (run_.stopping()) return;
    if (depth == run_.kept_depth) {
      for (const TestedNode& node : level) out.kept.push_back(node.cell);
    }
    if (depth + 2 == options_.depth) break;
    level = surviving_children(level, depth, out.stats);
  }
  test_children_of(level, depth, out.stats);
  // A curve's points are projected block by block (CurveProjector::capacity).
  const bool curve = set_.functions.size() == 2;
  const std::size_t at_a_time = curve ? 1 : BlockPlotter::blocks_at_a_time;
  for (std::size_t first = 0; first < level.size(); first += at_a_time) {
    if (run_.stopping()) return;
    const std::size_t count = std::min(at_a_time, level.size() - first);
    std::array<Cell, BlockPlotter::blocks_at_a_time> blocks{};
    std::array<bool, 8 * BlockPlotter::blocks_at_a_time> parents{};
    for (std::size_t i = 0; i < count; ++i) {
      blocks[i] = level[first + i].cell;
      for (std::size_t c = 0; c < 8; ++c) parents[8 * i + c] = child_holds_[8 * (first + i) + c];
    }
    plotter_.plot(blocks.data(), count, parents.data(), child_forms_.data() + 8 * first, pending_, nodes_, out.stats);
    if (curve || pending_.size() + BlockPlotter::max_points_per_block * at_a_time > normal_batch) emit_pending(out);
  }
}

std::vector<TestedNode> OctreeWorker::surviving_children(const std::vector<TestedNode>& level, int depth, EngineStats& stats) {
  test_children_of(level, depth, stats);
  std::vector<TestedNode> kept;
  for (std::size_t i = 0; i < 8 * level.size(); ++i) {
    const Cell child = child_of(level[i / 8].cell, static_cast<int>(i % 8));
    if (child_holds_[i] && in_region(child, depth + 1)) kept.push_back({child, child_forms_[i]});
  }
  return kept;
}

// Each node's eight children, after the node's form (SetExclusion::
// children_excluded), in batches of the exclusion test gathered across the
// nodes: into child_holds_ and child_forms_.
void OctreeWorker::test_children_of(const std::vector<TestedNode>& level, int depth, EngineStats& stats) {
  if (stats.depths.size() <= static_cast<std::size_t>(depth) + 1) stats.depths.resize(static_cast<std::size_t>(depth) + 2);
  stats.depths[static_cast<std::size_t>(depth)].nodes += level.size();
  child_holds_.assign(8 * level.size(), false);
  // Grown, never shrunk: resizing value-initialised the forms (a memset of
  // 160 bytes a child, 1.7% of Boy's engine), and each child's `known` is
  // set below, which is all that is read of a form not known.
  if (child_forms_.size() < 8 * level.size()) child_forms_.resize(8 * level.size());
  std::size_t gathered = 0;
  for (std::size_t i = 0; i < level.size(); ++i) {
    SetExclusion::Halves halves{};
    for (std::size_t a = 0; a < 3; ++a) {
      for (std::size_t h = 0; h < 2; ++h) halves[a][h] = rules::lattice_side(options_.box, a, 2 * level[i].cell[a] + static_cast<std::int64_t>(h), depth + 1);
    }
    const unsigned excluded = SetExclusion::children_excluded(level[i].form, set_.functions.size(), halves);
    stats.depths[static_cast<std::size_t>(depth) + 1].excluded_by_parent += static_cast<std::uint64_t>(std::popcount(excluded));
    for (std::size_t c = 0; c < 8; ++c) {
      child_forms_[8 * i + c].known = false;
      if (((excluded >> c) & 1U) != 0) continue;
      for (std::size_t a = 0; a < 3; ++a) boxes_[a][gathered] = halves[a][(c >> a) & 1];
      slot_[gathered++] = 8 * i + c;
      if (gathered < SetExclusion::batch) continue;
      test_gathered(gathered, stats, depth);
      gathered = 0;
    }
  }
  test_gathered(gathered, stats, depth);
}

// The exclusion test on the n gathered children (at depth + 1).
void OctreeWorker::test_gathered(std::size_t n, EngineStats& stats, int depth) {
  if (n == 0) return;
  stats.depths[static_cast<std::size_t>(depth) + 1].interval_evaluations += n;
  exclusion_.test(n, boxes_[0].data(), boxes_[1].data(), boxes_[2].data(), holds_.data(), nullptr, forms_.data());
  for (std::size_t k = 0; k < n; ++k) {
    child_holds_[slot_[k]] = holds_[k];
    if (forms_[k].known) child_forms_[slot_[k]] = forms_[k];
  }
}

std::vector<TestedNode> OctreeWorker::tested(const std::vector<Cell>& cells, int depth, EngineStats& stats) {
  if (stats.depths.size() <= static_cast<std::size_t>(depth)) stats.depths.resize(static_cast<std::size_t>(depth) + 1);
  stats.depths[static_cast<std::size_t>(depth)].interval_evaluations += cells.size();
  std::vector<TestedNode> nodes;
  for (std::size_t first = 0; first < cells.size(); first += SetExclusion::batch) {
    const std::size_t n = std::min(SetExclusion::batch, cells.size() - first);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t a = 0; a < 3; ++a) boxes_[a][i] = rules::lattice_side(options_.box, a, cells[first + i][a], depth);
    }
    exclusion_.test(n, boxes_[0].data(), boxes_[1].data(), boxes_[2].data(), holds_.data(), nullptr, forms_.data());
    for (std::size_t i = 0; i < n; ++i) nodes.push_back({cells[first + i], forms_[i]});
  }
  return nodes;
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
    singular_points_.corners_allow(n, {points_[0].data(), points_[1].data(), points_[2].data()},
                                   {v[0].data(), v[1].data(), v[2].data(), v[3].data()}, nodes_, allowed_.data());
    for (std::size_t i = 0; i < n; ++i) screen_[i] = !pending_[i].node_in_columns || allowed_[i];
    out.stats.depths[static_cast<std::size_t>(options_.depth)].point_evaluations +=
        singular_points_.test(set_.functions[0], n, {points_[0].data(), points_[1].data(), points_[2].data()},
                              {v[0].data(), v[1].data(), v[2].data(), v[3].data()}, screen_.data(), singular_.data());
  }
  if (n == 0) {
    pending_.clear();
    return;
  }
  static_assert(normal_batch % rules::column_lanes == 0 && normal_batch == NodeColumns::capacity);
  if (!curve) rules::unit_normals(n, values_[0][1].data(), values_[0][2].data(), values_[0][3].data());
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

// values_[0][1..3] hold the unit normals by now (rules::unit_normals).
void OctreeWorker::surface_point(std::size_t i, CloudPoint& point) const {
  const auto& v = values_[0];
  point.flags = static_cast<std::uint8_t>(pending_[i].flags | (singular_[i] ? Singular : 0));
  point.depth = static_cast<std::uint8_t>(options_.depth);
  point.kind = set_.kind;
  point.object = set_.object;
  for (std::size_t a = 0; a < 3; ++a) {
    point.position[a] = static_cast<float>(pending_[i].position[a]);
    point.normal[a] = static_cast<float>(v[a + 1][i]);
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
