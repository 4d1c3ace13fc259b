// isocloud-bench tables: the paper's Tables I, II and III at plot depth 9,
// measured here beside the paper's figures, with the brute-force time of
// evaluating every corner of the depth-9 grid, which the engine must beat.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <optional>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "commands.h"
#include "isocloud/codegen/compiled.h"
#include "isocloud/parser/surface_file.h"
#include "isocloud/runtime/engine.h"
#include "isocloud/scene/session.h"
#include "paper_surfaces.h"
#include "timing.h"

namespace isocloud::bench {

namespace {

// The paper's figures (TVCG 18(2) 2012): seconds, and millions of nodes.
struct PaperFigures {
  double nc, pc;                      // Table I: node centre, polygon centroid (CPU, with pruning)
  double interval_s, interval_nodes;  // Table II
  double affine_s, affine_nodes;
  double pruning_s, pruning_nodes;
  double cuda_s;  // Table III
};

const std::map<std::string, PaperFigures> paper = {
    {"mitre", {1.72, 2.53, 1.35, 1.75, 41.2, 1.42, 1.72, 1.40, 0.44}},
    {"cyclide", {24.50, 25.86, 6.98, 9.09, 87.0, 1.83, 24.5, 1.82, 1.84}},
    {"steiner", {5.83, 6.43, 2.04, 2.20, 20.4, 0.61, 5.83, 0.55, 0.82}},
    {"chmutov8", {272, 278, 34.7, 45.9, 251, 1.79, 272, 1.44, 5.56}},
    {"bohemian-star", {127, 132, 16.8, 18.5, 142, 1.18, 127, 0.84, 2.94}},
    {"boy", {28.89, 29.84, 6.91, 5.09, 131, 0.62, 28.9, 0.56, 1.52}},
    {"chmutov14", {0, 0, 0, 0, 0, 0, 0, 0, 26.41}},
};

constexpr int depth = 9;

struct Run {
  double seconds;  // median of the runs
  double million_points;
};

Run run(scene::Session& session, const scene::Scene& surface, runtime::ExclusionTest test, bool prune,
        runtime::RenderPoint point, int runs) {
  scene::Run r;
  r.depth = depth;
  r.test = test;
  r.prune = prune;
  r.render_point = point;
  std::size_t points = 0;
  session.functions(session.load(surface.surfaces.front()).plotted, test, r.backend);  // compiled before timing
  const double seconds = median_seconds(runs, [&] { points = session.fresh_cloud(surface, r).points.size(); });
  return {seconds, static_cast<double>(points) / 1e6};
}

// Seconds to compile the engine's kernels for the mvf test, timed in a fresh
// session since compiled expressions are cached.
double compile_seconds(const scene::Scene& surface) {
  scene::Session session(parser::SurfaceLibrary({ISOCLOUD_SOURCE_SURFACES}), 2);
  const ir::NodeId f = session.load(surface.surfaces.front()).plotted;
  const auto start = std::chrono::steady_clock::now();
  session.functions(f, runtime::ExclusionTest::MeanValue, codegen::Backend::Jit);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The cost of one reading of the steady clock, which each timed call below
// pays once within the time it measures.
double clock_reading_seconds() {
  constexpr int readings = 1 << 20;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < readings; ++i) static_cast<void>(std::chrono::steady_clock::now());
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / readings;
}

// The seconds that an mvf run's exclusion tests take (median of three runs):
// the engine is run with each thread's test timed call by call, and their
// time summed over its two threads is halved. The run holds these tests, so
// on two cores it takes at least this long.
double exclusion_test_seconds(scene::Session& session, const scene::LoadedSurface& loaded) {
  const runtime::SurfaceFunctions& f = session.functions(loaded.plotted, runtime::ExclusionTest::MeanValue, codegen::Backend::Jit);
  std::atomic<std::int64_t> nanoseconds{0}, calls{0};
  runtime::SurfaceFunctions timed = f;
  timed.make_enclosure = [&] {
    return runtime::BoxEnclosure([test = f.make_enclosure(), &nanoseconds, &calls](
                                     std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                                     const isocloud_interval* z, isocloud_interval* out, runtime::FormStart* starts) mutable {
      const auto start = std::chrono::steady_clock::now();
      const bool wrote = test(n, x, y, z, out, starts);
      nanoseconds.fetch_add(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start).count(),
                            std::memory_order_relaxed);
      calls.fetch_add(1, std::memory_order_relaxed);
      return wrote;
    });
  };
  runtime::EngineOptions options;
  options.box = {loaded.surface.box.lo, loaded.surface.box.hi};
  options.depth = depth;
  options.threads = 2;
  const double reading = clock_reading_seconds();
  std::vector<double> seconds;
  for (int run = 0; run < 3; ++run) {
    nanoseconds = 0;
    calls = 0;
    runtime::generate(timed, options);
    seconds.push_back((static_cast<double>(nanoseconds) * 1e-9 - static_cast<double>(calls) * reading) / 2);
  }
  return median(seconds);
}

// A thread's x, y, z and f of one plane of the grid.
struct GridPlane {
  explicit GridPlane(std::size_t size) : x(size), y(size), z(size), out(size) {}
  std::vector<double> x, y, z, out;
};

// f at all (2^depth + 1)^3 corners of the grid, batch by batch (a plane
// each), on 2 threads. Each thread reuses its planes' memory from run to
// run, as a brute force written for speed would: fresh pages for each plane
// cost more than evaluating it on this machine.
double brute_force(ir::Graph& g, ir::NodeId f, const parser::Box& box) {
  const auto compiled = codegen::compile(g, f, {.gradient = false, .interval = false, .mean_value = false});
  const int n = (1 << depth) + 1;
  tbb::enumerable_thread_specific<GridPlane> planes(static_cast<std::size_t>(n) * n);
  tbb::task_arena arena(2);
  return median_seconds(3, [&] {
    arena.execute([&] {
      tbb::parallel_for(0, n, [&](int k) {
        auto& [x, y, z, out] = planes.local();
        for (int j = 0; j < n; ++j) {
          for (int i = 0; i < n; ++i) {
            const std::size_t at = static_cast<std::size_t>(j) * n + i;
            x[at] = box.lo[0] + (box.hi[0] - box.lo[0]) * i / (n - 1);
            y[at] = box.lo[1] + (box.hi[1] - box.lo[1]) * j / (n - 1);
            z[at] = box.lo[2] + (box.hi[2] - box.lo[2]) * k / (n - 1);
          }
        }
        compiled->kernels().batch()(x.size(), x.data(), y.data(), z.data(), out.data());
      });
    });
  });
}


struct Measured {
  std::string name;
  Run nc, pc, intervals, affine, mvf;
  double compile, brute;
  double tests;  // exclusion_test_seconds of the mvf run
};

Measured measure(const parser::SurfaceLibrary& library, const std::string& name) {
  using runtime::ExclusionTest;
  using runtime::RenderPoint;
  scene::Session session(library, 2);
  const scene::Scene surface = scene::scene_of({{"surface", name}, {}});
  const scene::LoadedSurface& loaded = session.load(surface.surfaces.front());
  Measured m{name, {}, {}, {}, {}, {}, compile_seconds(surface), 0, 0};
  m.nc = run(session, surface, ExclusionTest::Interval, true, RenderPoint::Center, 3);
  m.pc = run(session, surface, ExclusionTest::Interval, true, RenderPoint::Centroid, 3);
  m.intervals = run(session, surface, ExclusionTest::Interval, false, RenderPoint::Centroid, 3);
  m.affine = run(session, surface, ExclusionTest::Affine, false, RenderPoint::Centroid, 1);
  m.mvf = run(session, surface, ExclusionTest::MeanValue, true, RenderPoint::Centroid, 5);
  m.tests = exclusion_test_seconds(session, loaded);
  m.brute = brute_force(session.graph(), loaded.root, loaded.surface.box);
  return m;
}

void print_table_one(const std::vector<Measured>& rows) {
  std::printf("Table I: interval test with pruning; node centre (NC) against polygon centroid (PC)\n");
  std::printf("%-14s %8s %8s %6s | %8s %8s %6s\n", "surface", "NC s", "PC s", "NC/PC", "paper NC", "PC", "NC/PC");
  for (const Measured& m : rows) {
    const PaperFigures& p = paper.at(m.name);
    if (p.nc == 0) continue;
    std::printf("%-14s %8.3f %8.3f %6.2f | %8.2f %8.2f %6.2f\n", m.name.c_str(), m.nc.seconds, m.pc.seconds,
                m.nc.seconds / m.pc.seconds, p.nc, p.pc, p.nc / p.pc);
  }
}

// Node counts scale with the box, which the paper does not give; the ratio
// of two tests' counts on the same box does not, so it is printed too.
void print_table_two(const std::vector<Measured>& rows) {
  std::printf("\nTable II: seconds and millions of points (the paper's \"nodes\"), ours | paper (CPU)\n");
  std::printf("%-14s %7s %6s %7s %6s %7s %6s | %6s %6s %6s %6s %6s %6s | %9s %13s\n", "surface", "int s", "Mpt",
              "aff s", "Mpt", "prune s", "Mpt", "int s", "Mpt", "aff s", "Mpt", "prn s", "Mpt", "prune/pap",
              "int/prune o|p");
  for (const Measured& m : rows) {
    const PaperFigures& p = paper.at(m.name);
    if (p.nc == 0) continue;
    std::printf("%-14s %7.3f %6.3f %7.3f %6.3f %7.3f %6.3f | %6.2f %6.2f %6.1f %6.2f %6.2f %6.2f | %9.2f %6.2f %6.2f\n",
                m.name.c_str(), m.intervals.seconds, m.intervals.million_points, m.affine.seconds,
                m.affine.million_points, m.pc.seconds, m.pc.million_points, p.interval_s, p.interval_nodes, p.affine_s,
                p.affine_nodes, p.pruning_s, p.pruning_nodes, m.pc.million_points / p.pruning_nodes,
                m.intervals.million_points / m.pc.million_points, p.interval_nodes / p.pruning_nodes);
  }
}

// Table III's targets: the engine faster than the grid, and within a tenth
// of the paper's CUDA time.
void print_table_three(const std::vector<Measured>& rows) {
  std::printf("\nTable III: mvf test with pruning, 2 threads, median of 5 runs, against f at every corner of the\n"
              "513^3 grid (batch kernel, 2 threads, median of 3), measured in this run; targets: below the grid,\n"
              "and at most a tenth of the paper's CUDA time\n");
  std::printf("%-14s %8s %6s %9s %8s %10s %8s %9s %5s %8s %10s\n", "surface", "ours s", "Mpt", "compile s", "grid s",
              "ours/grid", "CUDA s", "CUDA/10", "met", "tests s", "tests/grid");
  for (const Measured& m : rows) {
    const double target = paper.at(m.name).cuda_s / 10;
    const bool met = m.mvf.seconds < m.brute && m.mvf.seconds <= target;
    std::printf("%-14s %8.3f %6.3f %9.3f %8.3f %10.2f %8.2f %9.3f %5s %8.3f %10.2f\n", m.name.c_str(), m.mvf.seconds,
                m.mvf.million_points, m.compile, m.brute, m.mvf.seconds / m.brute, paper.at(m.name).cuda_s, target,
                met ? "yes" : "no", m.tests, m.tests / m.brute);
  }
  std::printf("tests s: what the mvf run's exclusion tests take, their time on both threads halved (median of 3 runs):\n"
              "a floor under the engine's time with these kernels on the boxes it tests. Where tests/grid is 1 or more,\n"
              "the engine can come below the grid only with fewer or cheaper tests.\n");
}

// The peak resident memory of a process that plots Chmutov's 14th at depth
// 10 (mvf, pruning, 2 threads) and nothing else: a child forked before this
// process starts any thread, so that its rusage is that run's alone.
std::optional<double> chmutov14_depth10_peak_mb(const parser::SurfaceLibrary& library) {
  const pid_t child = fork();
  if (child == 0) {
    scene::Session session(library, 2);
    scene::Run r;
    r.depth = 10;
    const std::size_t points = session.fresh_cloud(scene::scene_of({{"surface", "chmutov14"}, {}}), r).points.size();
    _exit(points > 0 ? 0 : 1);
  }
  int status = 0;
  rusage usage{};
  if (child < 0 || wait4(child, &status, 0, &usage) != child || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return std::nullopt;
  return static_cast<double>(usage.ru_maxrss) / 1024;
}

}  // namespace

int run_tables_bench(const parser::SurfaceLibrary& library, const std::vector<std::string>& only) {
  // First, while this process has no thread to lose in a fork.
  const bool chmutov14 = only.empty() || std::find(only.begin(), only.end(), "chmutov14") != only.end();
  const std::optional<double> peak = chmutov14 ? chmutov14_depth10_peak_mb(library) : std::nullopt;
  std::printf("Plot depth 9, 2 threads, the surface files' boxes. Engine seconds (compiling is apart).\n\n");
  std::vector<Measured> rows;
  for (const std::string& name : paper_surfaces()) {
    if (only.empty() || std::find(only.begin(), only.end(), name) != only.end()) rows.push_back(measure(library, name));
  }
  print_table_one(rows);
  print_table_two(rows);
  print_table_three(rows);
  if (peak) std::printf("\nChmutov 14th at depth 10 (mvf, pruning, 2 threads), a process of its own: peak memory %.0f MB.\n", *peak);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("\nPeak memory of the whole run: %.0f MB.\n", static_cast<double>(usage.ru_maxrss) / 1024);
  return 0;
}

}  // namespace isocloud::bench
