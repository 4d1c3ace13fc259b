// The octree subdivision, plotting nodes and pruning of the paper's Section
// II, run in its two phases (Section III) on CPU threads: breadth-first to a
// first depth, then depth-first within each node found, in parallel.
#include "isocloud/runtime/engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace isocloud::runtime {

namespace {

using Cell = std::array<std::int64_t, 3>;  // integer coordinates at a depth

struct Shared {
  Shared(const SurfaceFunctions& s, const EngineOptions& o) : surface(s), options(o) {}
  const SurfaceFunctions& surface;
  const EngineOptions& options;
  std::atomic<std::size_t> points{0};
  std::atomic<bool> stop{false};
  std::string stopped;
  std::mutex mutex;  // for `stopped` and the progress callback

  bool stopping() {
    if (stop.load(std::memory_order_relaxed)) return true;
    if (options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed)) halt("cancelled");
    return stop.load(std::memory_order_relaxed);
  }
  void halt(const std::string& why) {
    std::lock_guard lock(mutex);
    if (stopped.empty()) stopped = why;
    stop = true;
  }
};

// The output of one depth-first task.
struct TaskResult {
  std::vector<CloudPoint> points;
  EngineStats stats;
};

// Scratch memory and the exclusion test of one thread.
class Worker {
 public:
  explicit Worker(Shared& shared)
      : shared_(shared), options_(shared.options), surface_(shared.surface), enclose_(surface_.make_enclosure()) {
    for (std::size_t d = 0; d < inverse_power_of_two_.size(); ++d)
      inverse_power_of_two_[d] = std::ldexp(1.0, -static_cast<int>(d));  // exact, as is i * 2^-d
  }

  // Depth-first from a node at `depth` that may hold the surface.
  void subdivide(const Cell& cell, int depth, TaskResult& out) {
    if (shared_.stopping()) return;
    std::vector<Cell> children = surviving_children(cell, depth, out.stats);
    if (depth + 1 == options_.depth) {
      plot(cell, children, out);
      return;
    }
    for (const Cell& child : children) subdivide(child, depth + 1, out);
  }

  // The children of a node that the exclusion test cannot exclude, in Morton order.
  std::vector<Cell> surviving_children(const Cell& cell, int depth, EngineStats& stats) {
    grow_stats(stats, depth + 1);
    ++stats.depths[static_cast<std::size_t>(depth)].nodes;
    stats.depths[static_cast<std::size_t>(depth) + 1].interval_evaluations += 8;
    for (int c = 0; c < 8; ++c) {
      const Cell child = {2 * cell[0] + (c & 1), 2 * cell[1] + ((c >> 1) & 1), 2 * cell[2] + ((c >> 2) & 1)};
      for (int a = 0; a < 3; ++a) box_[a][static_cast<std::size_t>(c)] = side(child[a], depth + 1, a);
    }
    enclose_(8, box_[0].data(), box_[1].data(), box_[2].data(), enclosure_.data());
    std::vector<Cell> kept;
    for (int c = 0; c < 8; ++c) {
      if (may_hold_surface(enclosure_[static_cast<std::size_t>(c)]))
        kept.push_back({2 * cell[0] + (c & 1), 2 * cell[1] + ((c >> 1) & 1), 2 * cell[2] + ((c >> 2) & 1)});
    }
    return kept;
  }

  static bool may_hold_surface(isocloud_interval r) { return r.lo <= 0 && r.hi >= 0; }

 private:
  static void grow_stats(EngineStats& stats, int depth) {
    if (stats.depths.size() <= static_cast<std::size_t>(depth)) stats.depths.resize(static_cast<std::size_t>(depth) + 1);
  }

  // A coordinate of the lattice at `depth`: the same double for the same
  // integer, so that neighbouring cells share their corners exactly.
  double coordinate(std::int64_t i, int depth, int axis) const {
    const double lo = options_.box.lo[static_cast<std::size_t>(axis)];
    const double hi = options_.box.hi[static_cast<std::size_t>(axis)];
    return lo + (hi - lo) * (static_cast<double>(i) * inverse_power_of_two_[static_cast<std::size_t>(depth)]);
  }
  isocloud_interval side(std::int64_t i, int depth, int axis) const {
    return isocloud_iv_make(coordinate(i, depth, axis), coordinate(i + 1, depth, axis));
  }

  // The plotting nodes (children of `parent` at the plot depth): their
  // corners are the parent's 3x3x3 lattice, evaluated once in one batch.
  void plot(const Cell& parent, const std::vector<Cell>& children, TaskResult& out) {
    if (children.empty()) return;
    const int depth = options_.depth;
    for (int n = 0; n < 27; ++n) {
      lattice_[0][static_cast<std::size_t>(n)] = coordinate(2 * parent[0] + n % 3, depth, 0);
      lattice_[1][static_cast<std::size_t>(n)] = coordinate(2 * parent[1] + (n / 3) % 3, depth, 1);
      lattice_[2][static_cast<std::size_t>(n)] = coordinate(2 * parent[2] + n / 9, depth, 2);
    }
    surface_.batch(27, lattice_[0].data(), lattice_[1].data(), lattice_[2].data(), values_.data());
    out.stats.depths[static_cast<std::size_t>(depth)].point_evaluations += 27;
    for (const Cell& cell : children) {
      ++out.stats.plotting_nodes;
      double corner[8];
      for (int c = 0; c < 8; ++c) {
        const std::int64_t i = cell[0] - 2 * parent[0] + (c & 1), j = cell[1] - 2 * parent[1] + ((c >> 1) & 1),
                           k = cell[2] - 2 * parent[2] + ((c >> 2) & 1);
        corner[c] = values_[static_cast<std::size_t>(i + 3 * j + 9 * k)];
      }
      if (changes_sign(corner)) {
        emit(cell, render_point(cell, corner), SignChange, corner, out);
      } else if (!options_.prune || !pruned(cell, out.stats)) {
        emit(cell, centre(cell), Quandary, corner, out);
      } else {
        ++out.stats.pruned;
      }
    }
  }

  static bool changes_sign(const double corner[8]) {
    bool negative = false, positive = false;
    for (int c = 0; c < 8; ++c) {
      negative = negative || corner[c] <= 0;
      positive = positive || corner[c] >= 0;
    }
    return negative && positive;
  }

  std::array<double, 3> centre(const Cell& cell) const {
    const int d = options_.depth;
    std::array<double, 3> p{};
    for (int a = 0; a < 3; ++a) p[static_cast<std::size_t>(a)] = 0.5 * (coordinate(cell[a], d, a) + coordinate(cell[a] + 1, d, a));
    return p;
  }

  // The node centre, or the centroid of the polygon the surface cuts from the
  // node: the mean of the roots on its edges, each found by linear
  // interpolation between the corner values (Table I's "PC").
  std::array<double, 3> render_point(const Cell& cell, const double corner[8]) const {
    if (options_.render_point == RenderPoint::Center) return centre(cell);
    std::array<double, 3> sum{0, 0, 0};
    int roots = 0;
    for (int a = 0; a < 8; ++a) {
      for (int axis = 0; axis < 3; ++axis) {
        const int b = a | (1 << axis);
        if (b == a) continue;  // each edge once, from its lower corner
        const double fa = corner[a], fb = corner[b];
        if (!((fa <= 0 && fb >= 0) || (fa >= 0 && fb <= 0)) || fa == fb) continue;
        const double t = fa / (fa - fb);
        for (int k = 0; k < 3; ++k) {
          const std::int64_t i = cell[static_cast<std::size_t>(k)] + ((a >> k) & 1);
          const double lo = coordinate(i, options_.depth, k);
          sum[static_cast<std::size_t>(k)] += k == axis ? lo + t * (coordinate(i + 1, options_.depth, k) - lo) : lo;
        }
        ++roots;
      }
    }
    if (roots == 0) return centre(cell);
    for (double& s : sum) s /= roots;
    return sum;
  }

  // Section II-A: the node is a false positive when three or more of its 26
  // neighbours are closer to the surface than the node and may hold it. The
  // neighbours' centres are evaluated in one batch; then the closer ones are
  // given the exclusion test, closest first, until the answer is known.
  bool pruned(const Cell& cell, EngineStats& stats) {
    const int d = options_.depth;
    std::array<Cell, 27> neighbour{};
    for (int n = 0; n < 27; ++n) {
      neighbour[static_cast<std::size_t>(n)] = {cell[0] + n % 3 - 1, cell[1] + (n / 3) % 3 - 1, cell[2] + n / 9 - 1};
      const std::array<double, 3> c = centre(neighbour[static_cast<std::size_t>(n)]);
      for (std::size_t a = 0; a < 3; ++a) centres_[a][static_cast<std::size_t>(n)] = c[a];
    }
    surface_.batch(27, centres_[0].data(), centres_[1].data(), centres_[2].data(), values_.data());
    DepthStats& here = stats.depths[static_cast<std::size_t>(d)];
    here.point_evaluations += 27;
    const auto closeness = [&](int n) {
      const double v = std::fabs(values_[static_cast<std::size_t>(n)]);
      if (options_.closeness == Closeness::Value) return v;
      double g[3];
      surface_.gradient(centres_[0][static_cast<std::size_t>(n)], centres_[1][static_cast<std::size_t>(n)],
                        centres_[2][static_cast<std::size_t>(n)], g);
      ++here.point_evaluations;
      return v / std::hypot(g[0], g[1], g[2]);
    };
    const double own = closeness(13);
    // The closer neighbours, closest first: the likeliest to hold the surface.
    std::array<std::pair<double, int>, 26> closer{};
    std::size_t count = 0;
    for (int n = 0; n < 27; ++n) {
      if (n == 13) continue;
      const double c = closeness(n);
      if (c < own) closer[count++] = {c, n};
    }
    if (count < 3) return false;
    std::sort(closer.begin(), closer.begin() + static_cast<std::ptrdiff_t>(count));
    int present = 0;
    for (std::size_t i = 0; i < count && present < 3 && present + static_cast<int>(count - i) >= 3; ++i) {
      const Cell& other = neighbour[static_cast<std::size_t>(closer[i].second)];
      isocloud_interval side_of[3];
      for (int a = 0; a < 3; ++a) side_of[a] = side(other[static_cast<std::size_t>(a)], d, a);
      isocloud_interval enclosure;
      enclose_(1, &side_of[0], &side_of[1], &side_of[2], &enclosure);
      ++here.interval_evaluations;
      present += may_hold_surface(enclosure);
    }
    return present >= 3;
  }

  void emit(const Cell& cell, const std::array<double, 3>& p, std::uint8_t flags, const double corner[8],
            TaskResult& out) {
    if (shared_.points.fetch_add(1, std::memory_order_relaxed) >= options_.max_points) {
      shared_.halt("--max-points reached");
      return;
    }
    double g[3];
    surface_.gradient(p[0], p[1], p[2], g);
    const double length = std::hypot(g[0], g[1], g[2]);
    // Singular where the gradient predicts much less change across the node
    // than its corners show (f then varies to second order): self-intersections, rays, singular points.
    double spread = 0;
    for (int c = 0; c < 8; ++c) spread = std::max(spread, std::fabs(corner[c]));
    const double cell_size = coordinate(cell[0] + 1, options_.depth, 0) - coordinate(cell[0], options_.depth, 0);
    if (!(length * cell_size > 0.1 * spread) || !std::isfinite(length)) flags |= Singular;
    CloudPoint point{};
    for (int a = 0; a < 3; ++a) {
      point.position[a] = static_cast<float>(p[static_cast<std::size_t>(a)]);
      point.normal[a] = length > 0 && std::isfinite(length) ? static_cast<float>(g[a] / length) : 0.0F;
    }
    point.flags = flags;
    out.points.push_back(point);
  }

  Shared& shared_;
  const EngineOptions& options_;
  const SurfaceFunctions& surface_;
  BoxEnclosure enclose_;
  std::array<std::array<isocloud_interval, 27>, 3> box_{};
  std::array<isocloud_interval, 27> enclosure_{};
  std::array<std::array<double, 27>, 3> lattice_{}, centres_{};
  std::array<double, 27> values_{};
  std::array<double, 22> inverse_power_of_two_{};  // up to the largest plot depth, plus one
};

void merge(EngineStats& into, const EngineStats& part) {
  if (into.depths.size() < part.depths.size()) into.depths.resize(part.depths.size());
  for (std::size_t d = 0; d < part.depths.size(); ++d) {
    into.depths[d].nodes += part.depths[d].nodes;
    into.depths[d].interval_evaluations += part.depths[d].interval_evaluations;
    into.depths[d].point_evaluations += part.depths[d].point_evaluations;
  }
  into.plotting_nodes += part.plotting_nodes;
  into.pruned += part.pruned;
}

// Phase one: breadth-first from the root until there are enough nodes to
// share among the threads, or the level above the plot depth is reached.
std::vector<Cell> first_phase(Worker& worker, int& depth, std::size_t wanted, EngineStats& stats, const EngineOptions& o) {
  std::vector<Cell> level = {{0, 0, 0}};
  depth = 0;
  while (depth + 1 < o.depth && !level.empty() && level.size() < wanted) {
    std::vector<Cell> next;
    for (const Cell& cell : level) {
      const std::vector<Cell> children = worker.surviving_children(cell, depth, stats);
      next.insert(next.end(), children.begin(), children.end());
    }
    level = std::move(next);
    ++depth;
  }
  return level;
}

}  // namespace

PointCloud generate(const SurfaceFunctions& surface, const EngineOptions& options) {
  if (options.depth < 1 || options.depth > 20) throw std::invalid_argument("the plot depth must be from 1 to 20");
  for (int a = 0; a < 3; ++a) {
    if (!(options.box.lo[static_cast<std::size_t>(a)] < options.box.hi[static_cast<std::size_t>(a)]))
      throw std::invalid_argument("each lower bound of the box must be below its upper bound");
  }
  const auto start = std::chrono::steady_clock::now();
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  Shared shared{surface, options};
  PointCloud cloud;

  // The root is tested like any child: by its own enclosure.
  Worker root_worker(shared);
  std::vector<TaskResult> results;
  int first_depth = 0;
  std::vector<Cell> tasks;
  {
    isocloud_interval out;
    const isocloud_interval x = isocloud_iv_make(options.box.lo[0], options.box.hi[0]);
    const isocloud_interval y = isocloud_iv_make(options.box.lo[1], options.box.hi[1]);
    const isocloud_interval z = isocloud_iv_make(options.box.lo[2], options.box.hi[2]);
    surface.make_enclosure()(1, &x, &y, &z, &out);
    cloud.stats.depths.resize(1);
    cloud.stats.depths[0].interval_evaluations = 1;
    if (Worker::may_hold_surface(out)) tasks = first_phase(root_worker, first_depth, 64 * static_cast<std::size_t>(threads), cloud.stats, options);
  }

  results.resize(tasks.size());
  tbb::enumerable_thread_specific<Worker> workers([&] { return Worker(shared); });
  std::atomic<std::size_t> done{0};
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tasks.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
      Worker& worker = workers.local();
      for (std::size_t t = r.begin(); t != r.end(); ++t) {
        worker.subdivide(tasks[t], first_depth, results[t]);
        const std::size_t finished = done.fetch_add(1) + 1;
        if (options.progress) {
          std::lock_guard lock(shared.mutex);
          options.progress(static_cast<double>(finished) / static_cast<double>(tasks.size()));
        }
      }
    });
  });

  std::size_t total = 0;
  for (const TaskResult& r : results) total += r.points.size();
  cloud.points.reserve(total);
  for (TaskResult& r : results) {
    cloud.points.insert(cloud.points.end(), r.points.begin(), r.points.end());
    merge(cloud.stats, r.stats);
  }
  if (cloud.stats.depths.size() < static_cast<std::size_t>(options.depth) + 1)
    cloud.stats.depths.resize(static_cast<std::size_t>(options.depth) + 1);
  cloud.stats.stopped = shared.stopped;
  cloud.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return cloud;
}

}  // namespace isocloud::runtime
