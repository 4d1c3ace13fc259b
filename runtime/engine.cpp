// The octree subdivision, plotting nodes and pruning of the paper's Section
// II, run in its two phases (Section III) on CPU threads: breadth-first to a
// first depth, then depth-first within each node found, in parallel; or,
// resuming, depth-first from the nodes a run kept.
#include "isocloud/runtime/engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <stdexcept>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "cloud_assembly.h"
#include "octree_worker.h"

namespace isocloud::runtime {

namespace {

void merge(EngineStats& into, const EngineStats& part) {
  if (into.depths.size() < part.depths.size()) into.depths.resize(part.depths.size());
  for (std::size_t d = 0; d < part.depths.size(); ++d) {
    into.depths[d].nodes += part.depths[d].nodes;
    into.depths[d].interval_evaluations += part.depths[d].interval_evaluations;
    into.depths[d].excluded_by_parent += part.depths[d].excluded_by_parent;
    into.depths[d].point_evaluations += part.depths[d].point_evaluations;
  }
  into.plotting_nodes += part.plotting_nodes;
  into.pruned += part.pruned;
  into.proven += part.proven;
  into.refuted += part.refuted;
  into.shared += part.shared;
  into.off_curve += part.off_curve;
}

// The level a run keeps: four above the plot depth, where a node stands for
// 4096 plotting nodes, so that keeping them costs next to nothing (the
// plotting blocks, 64 times as many, cost a quarter of a large run's time in
// page faults).
int kept_depth(const EngineOptions& options) { return std::max(options.depth - 4, 0); }

// Phase one: breadth-first from `level`, the nodes at `depth` (the root, or
// a resumed octree's cells), until there are enough nodes to share among
// the threads, or the level of the plotting blocks (two above the plot depth) is reached.
std::vector<TestedNode> first_phase(OctreeWorker& worker, std::vector<TestedNode> level, int& depth, std::size_t wanted,
                                    EngineStats& stats, const EngineOptions& o, int kept_level, std::vector<Cell>& kept) {
  while (depth + 2 < o.depth && !level.empty() && level.size() < wanted) {
    if (depth == kept_level) {  // the tasks start below the kept level
      kept.clear();
      for (const TestedNode& node : level) kept.push_back(node.cell);
    }
    level = worker.surviving_children(level, depth, stats);
    ++depth;
  }
  return level;
}

// The tasks' statistics, and the nodes they kept as the kept octree, in task order.
void gather(const std::vector<TaskResult>& results, PointCloud& cloud) {
  for (const TaskResult& result : results) {
    merge(cloud.stats, result.stats);
    cloud.octree.cells.insert(cloud.octree.cells.end(), result.kept.begin(), result.kept.end());
  }
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

// Points have float coordinates: the box must lie within their range, and a
// node at the plot depth must span a few of their steps where the box lies
// farthest from the origin, or neighbouring nodes' points would coincide
// (a box of +-2^-160 put every point at the origin).
void check_representable(const Box& box, int depth) {
  constexpr int steps_per_node = 4;
  for (std::size_t a = 0; a < 3; ++a) {
    const double farthest = std::max(std::fabs(box.lo[a]), std::fabs(box.hi[a]));
    if (farthest > std::numeric_limits<float>::max())
      throw std::invalid_argument("the box reaches " + number(farthest) + ", beyond " +
                                  number(std::numeric_limits<float>::max()) +
                                  ", the range of the float coordinates that points have");
    const auto far = static_cast<float>(farthest);
    const double step = std::max<double>(std::nextafter(far, std::numeric_limits<float>::infinity()) - far,
                                         std::numeric_limits<float>::min());
    const double node = std::ldexp(box.hi[a] - box.lo[a], -depth);
    if (node < steps_per_node * step)
      throw std::invalid_argument("at depth " + std::to_string(depth) + " the box's nodes are " + number(node) +
                                  " wide along " + "xyz"[a] + ", less than " + std::to_string(steps_per_node) +
                                  " steps of a float coordinate near " + number(farthest) + " (" + number(step) +
                                  "): use a lower depth or a wider box");
  }
}

void check(const ImplicitSet& set, const EngineOptions& options) {
  check_set(set);
  if (options.depth < min_plot_depth || options.depth > max_plot_depth)
    throw std::invalid_argument("the plot depth must be from " + std::to_string(min_plot_depth) + " to " +
                                std::to_string(max_plot_depth));
  for (std::size_t a = 0; a < 3; ++a) {
    if (!(options.box.lo[a] < options.box.hi[a]))
      throw std::invalid_argument("each lower bound of the box must be below its upper bound");
  }
  check_representable(options.box, options.depth);
}

int thread_count(const EngineOptions& options) {
  return options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
}

// Enough tasks for the threads to share the work evenly.
std::size_t tasks_wanted(const EngineOptions& o) { return 64 * static_cast<std::size_t>(thread_count(o)); }

// A thread's worker, and the last task it ran. The cloud takes the tasks in
// order, so once that one is in, so are all of the worker's points.
struct TaskRunner {
  explicit TaskRunner(SharedRun& shared) : worker(shared) {}
  OctreeWorker worker;
  std::optional<std::size_t> last;
};

// Phase two: the depth-first subdivision of each task (nodes at `depth`) on
// the threads, taken in task order so that they finish nearly in it, and
// their points put together into the cloud as they do (cloud_assembly.h).
void run_tasks(SharedRun& shared, const std::vector<TestedNode>& tasks, int depth, PointCloud& cloud) {
  const EngineOptions& options = shared.options;
  std::vector<TaskResult> results(tasks.size());
  CloudAssembly assembly(results, cloud.points, options.max_points);
  tbb::enumerable_thread_specific<TaskRunner> runners([&] { return TaskRunner(shared); });
  std::atomic<std::size_t> next{0}, done{0};
  const int threads = thread_count(options);
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(0, threads, [&](int) {
      TaskRunner& runner = runners.local();
      for (std::size_t t = next++; t < tasks.size() && !tbb::is_current_task_group_canceling(); t = next++) {
        if (!runner.last || assembly.placed(*runner.last)) runner.worker.reuse_arena();
        runner.worker.run_task(tasks[t], depth, results[t]);
        runner.last = t;
        assembly.finish(t);
        const std::size_t finished = done.fetch_add(1) + 1;
        if (options.progress) {
          std::lock_guard lock(shared.mutex);
          options.progress(static_cast<double>(finished) / static_cast<double>(tasks.size()));
        }
      }
    });
  });
  cloud.octree.box = options.box;
  cloud.octree.depth = shared.kept_depth;
  gather(results, cloud);
  if (cloud.stats.depths.size() < static_cast<std::size_t>(options.depth) + 1)
    cloud.stats.depths.resize(static_cast<std::size_t>(options.depth) + 1);
  cloud.stats.stopped = shared.stopped;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

bool meets_region(const EngineOptions& options, const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  if (options.region && !rules::meets(*options.region, lo, hi)) return false;
  for (const HalfSpace& h : options.half_spaces) {
    double farthest = h.offset;
    for (std::size_t a = 0; a < 3; ++a) farthest += h.normal[a] * (h.normal[a] >= 0 ? hi[a] : lo[a]);
    if (!(farthest >= 0)) return false;
  }
  return true;
}

PointCloud generate(const ImplicitSet& set, const EngineOptions& options) {
  check(set, options);
  const auto start = std::chrono::steady_clock::now();
  SharedRun shared{set, options};
  shared.kept_depth = kept_depth(options);
  PointCloud cloud;
  // The root is tested like any child: by its own enclosure.
  OctreeWorker root_worker(shared);
  int first_depth = 0;
  std::vector<TestedNode> tasks;
  {
    // The root's box on the lattice, as every node's: lo + (hi - lo) need not
    // be hi, and its children must lie inside the box its form was made on.
    SetExclusion exclusion(set);
    const isocloud_interval x = rules::lattice_side(options.box, 0, 0, 0), y = rules::lattice_side(options.box, 1, 0, 0),
                            z = rules::lattice_side(options.box, 2, 0, 0);
    bool holds = false;
    TestedNode root{{0, 0, 0}, {}};
    exclusion.test(1, &x, &y, &z, &holds, nullptr, &root.form);
    cloud.stats.depths.resize(1);
    cloud.stats.depths[0].interval_evaluations = 1;
    if (holds && root_worker.in_region(root.cell, 0))
      tasks = first_phase(root_worker, {root}, first_depth, tasks_wanted(options), cloud.stats, options, shared.kept_depth,
                          cloud.octree.cells);
  }
  run_tasks(shared, tasks, first_depth, cloud);
  cloud.stats.seconds = seconds_since(start);
  return cloud;
}

PointCloud generate(const SurfaceFunctions& surface, const EngineOptions& options) {
  return generate(ImplicitSet{{std::cref(surface)}, ObjectKind::Surface, 0}, options);
}

PointCloud resume(const ImplicitSet& set, const KeptOctree& octree, const EngineOptions& deeper) {
  check(set, deeper);
  if (octree.box.lo != deeper.box.lo || octree.box.hi != deeper.box.hi)
    throw std::invalid_argument("an octree is resumed on the box it was made on");
  if (deeper.depth < octree.depth + 2)
    throw std::invalid_argument("an octree is resumed at a plot depth at least two below its cells'");
  const auto start = std::chrono::steady_clock::now();
  SharedRun shared{set, deeper};
  shared.kept_depth = kept_depth(deeper);
  PointCloud cloud;
  int first_depth = octree.depth;
  std::vector<TestedNode> tasks;
  {
    OctreeWorker worker(shared);
    std::vector<Cell> cells;
    for (const Cell& cell : octree.cells) {
      if (worker.in_region(cell, octree.depth)) cells.push_back(cell);
    }
    // A small region meets few kept cells: split them as a run from the root does, so that the threads share the work.
    tasks = first_phase(worker, worker.tested(cells, octree.depth, cloud.stats), first_depth, tasks_wanted(deeper), cloud.stats, deeper,
                        shared.kept_depth, cloud.octree.cells);
  }
  run_tasks(shared, tasks, first_depth, cloud);
  cloud.stats.seconds = seconds_since(start);
  return cloud;
}

}  // namespace isocloud::runtime
