// isocloud-bench tables: the paper's Tables I, II and III at plot depth 9,
// measured here beside the paper's figures, with the brute-force time of
// evaluating every corner of the depth-9 grid for scale.
#include <sys/resource.h>

#include <cstdio>
#include <map>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "commands.h"
#include "isocloud/parser/surface_file.h"
#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/surface_compiler.h"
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
  double seconds;
  double million_points;
};

Run run(ir::Graph& g, ir::NodeId f, const parser::Surface& s, runtime::ExclusionTest test, bool prune,
        runtime::RenderPoint point) {
  runtime::EngineOptions o;
  o.box = {s.box.lo, s.box.hi};
  o.depth = depth;
  o.prune = prune;
  o.render_point = point;
  o.threads = 2;
  const runtime::SurfaceFunctions functions = runtime::compile_surface(g, f, test);
  const runtime::PointCloud cloud = runtime::generate(functions, o);
  return {cloud.stats.seconds, static_cast<double>(cloud.points.size()) / 1e6};
}

// f at all (2^depth + 1)^3 corners of the grid, batch by batch, on 2 threads.
double brute_force(ir::Graph& g, ir::NodeId f, const parser::Box& box) {
  const auto compiled = codegen::compile(g, f, {.gradient = false, .interval = false, .mean_value = false});
  const int n = (1 << depth) + 1;
  tbb::task_arena arena(2);
  return median_seconds(3, [&] {
    arena.execute([&] {
      tbb::parallel_for(0, n, [&](int k) {
        std::vector<double> x(static_cast<std::size_t>(n) * n), y(x.size()), z(x.size()), out(x.size());
        for (int j = 0; j < n; ++j) {
          for (int i = 0; i < n; ++i) {
            const std::size_t at = static_cast<std::size_t>(j) * n + i;
            x[at] = box.lo[0] + (box.hi[0] - box.lo[0]) * i / (n - 1);
            y[at] = box.lo[1] + (box.hi[1] - box.lo[1]) * j / (n - 1);
            z[at] = box.lo[2] + (box.hi[2] - box.lo[2]) * k / (n - 1);
          }
        }
        compiled->kernels().batch(x.size(), x.data(), y.data(), z.data(), out.data());
      });
    });
  });
}

}  // namespace

int run_tables_bench(const parser::SurfaceLibrary& library) {
  std::printf("Plot depth 9, 2 threads; ours beside the paper's CPU (Tables I, II) and CUDA (Table III) figures.\n");
  std::printf("s: seconds; Mpt: millions of points (the paper's \"nodes\"). Boxes: the surface files'.\n\n");
  std::printf("%-14s | %-23s | %-31s | %-31s | %-31s | %-26s | %s\n", "", "Table I: s, NC / PC",
              "Table II intervals: s, Mpt", "Table II affine: s, Mpt", "Table II pruning: s, Mpt",
              "Table III mvf+pruning: s", "brute s");
  std::printf("%-14s | %11s %11s | %15s %15s | %15s %15s | %15s %15s | %8s %8s %8s | %s\n", "surface", "ours",
              "paper", "ours", "paper", "ours", "paper", "ours", "paper", "ours", "CUDA", "CUDA/5", "");
  using runtime::ExclusionTest;
  using runtime::RenderPoint;
  for (const std::string& name : paper_surfaces()) {
    const parser::Surface s = parser::read_surface_file(*library.find(name));
    ir::Graph g;
    const ir::NodeId f = parser::build(s, g, {});
    const PaperFigures& p = paper.at(name);
    const Run nc = run(g, f, s, ExclusionTest::Interval, true, RenderPoint::Center);
    const Run pc = run(g, f, s, ExclusionTest::Interval, true, RenderPoint::Centroid);
    const Run intervals = run(g, f, s, ExclusionTest::Interval, false, RenderPoint::Centroid);
    const Run affine = run(g, f, s, ExclusionTest::Affine, false, RenderPoint::Centroid);
    const Run mvf = run(g, f, s, ExclusionTest::MeanValue, true, RenderPoint::Centroid);
    std::printf("%-14s | %5.2f/%5.2f %5.4g/%5.4g | %6.2f %6.2f  %6.4g %6.4g | %6.2f %6.2f  %6.4g %6.4g | %6.2f %6.2f  "
                "%6.4g %6.4g | %8.3f %8.2f %8.3f | %.3f\n",
                name.c_str(), nc.seconds, pc.seconds, p.nc, p.pc, intervals.seconds, intervals.million_points,
                p.interval_s, p.interval_nodes, affine.seconds, affine.million_points, p.affine_s, p.affine_nodes,
                pc.seconds, pc.million_points, p.pruning_s, p.pruning_nodes, mvf.seconds, p.cuda_s, p.cuda_s / 5,
                brute_force(g, f, s.box));
    std::fflush(stdout);
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("\nPeak memory of the whole run: %.0f MB. chmutov14 is not in Tables I and II (zeros there).\n",
              static_cast<double>(usage.ru_maxrss) / 1024);
  return 0;
}

}  // namespace isocloud::bench
