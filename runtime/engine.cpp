// The octree subdivision, plotting nodes and pruning of the paper's Section
// II, run in its two phases (Section III) on CPU threads: breadth-first to a
// first depth, then depth-first within each node found, in parallel.
#include "isocloud/runtime/engine.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "isocloud/runtime/octree_worker.h"

namespace isocloud::runtime {

namespace {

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
// share among the threads, or the level of the plotting blocks (two above the plot depth) is reached.
std::vector<Cell> first_phase(OctreeWorker& worker, int& depth, std::size_t wanted, EngineStats& stats, const EngineOptions& o) {
  std::vector<Cell> level = {{0, 0, 0}};
  depth = 0;
  while (depth + 2 < o.depth && !level.empty() && level.size() < wanted) {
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

// The tasks' points, in task order (Morton order), copied in parallel.
void gather(std::vector<TaskResult>& results, PointCloud& cloud, tbb::task_arena& arena) {
  std::vector<std::size_t> offset(results.size() + 1, 0);
  for (std::size_t t = 0; t < results.size(); ++t) {
    offset[t + 1] = offset[t] + results[t].points.size();
    merge(cloud.stats, results[t].stats);
  }
  cloud.points.resize(offset.back());
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, results.size(), [&](std::size_t t) {
      std::copy(results[t].points.begin(), results[t].points.end(), cloud.points.begin() + static_cast<std::ptrdiff_t>(offset[t]));
      results[t].points = {};
    });
  });
}

}  // namespace

PointCloud generate(const SurfaceFunctions& surface, const EngineOptions& options) {
  if (options.depth < min_plot_depth || options.depth > max_plot_depth)
    throw std::invalid_argument("the plot depth must be from " + std::to_string(min_plot_depth) + " to " +
                                std::to_string(max_plot_depth));
  for (int a = 0; a < 3; ++a) {
    if (!(options.box.lo[static_cast<std::size_t>(a)] < options.box.hi[static_cast<std::size_t>(a)]))
      throw std::invalid_argument("each lower bound of the box must be below its upper bound");
  }
  const auto start = std::chrono::steady_clock::now();
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  SharedRun shared{surface, options};
  PointCloud cloud;

  // The root is tested like any child: by its own enclosure.
  OctreeWorker root_worker(shared);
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
    if (may_hold_surface(out)) tasks = first_phase(root_worker, first_depth, 64 * static_cast<std::size_t>(threads), cloud.stats, options);
  }

  results.resize(tasks.size());
  tbb::enumerable_thread_specific<OctreeWorker> workers([&] { return OctreeWorker(shared); });
  std::atomic<std::size_t> done{0};
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tasks.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
      OctreeWorker& worker = workers.local();
      for (std::size_t t = r.begin(); t != r.end(); ++t) {
        worker.run_task(tasks[t], first_depth, results[t]);
        const std::size_t finished = done.fetch_add(1) + 1;
        if (options.progress) {
          std::lock_guard lock(shared.mutex);
          options.progress(static_cast<double>(finished) / static_cast<double>(tasks.size()));
        }
      }
    });
  });

  gather(results, cloud, arena);
  if (cloud.stats.depths.size() < static_cast<std::size_t>(options.depth) + 1)
    cloud.stats.depths.resize(static_cast<std::size_t>(options.depth) + 1);
  cloud.stats.stopped = shared.stopped;
  cloud.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return cloud;
}

}  // namespace isocloud::runtime
