// isocloud-bench eval: the compiled evaluators per paper surface: JIT compile
// time, batch point and interval throughput, the cost of sound rounding, and
// the JIT's batch time against the same kernels compiled ahead of time by the
// system compiler (-O3 -march=native -ffp-contract=off), measured side by side.
#include <dlfcn.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "commands.h"
#include "isocloud/codegen/compiled.h"
#include "isocloud/codegen/emit.h"
#include "isocloud/ir/curvature.h"
#include "isocloud/ir/printer.h"
#include "isocloud/parser/surface_file.h"
#include "paper_surfaces.h"
#include "timing.h"

namespace isocloud::bench {

namespace {

namespace fs = std::filesystem;

constexpr std::size_t points = 16384;

struct Samples {
  std::vector<double> x, y, z, out;
  std::vector<isocloud_interval> bx, by, bz, bout;
};

// Points in the box, and boxes of 1/512 of it (depth 9) around them.
Samples samples(const parser::Box& box) {
  std::mt19937 rng(5);
  Samples s;
  for (std::size_t i = 0; i < points; ++i) {
    double p[3];
    for (int a = 0; a < 3; ++a) p[a] = std::uniform_real_distribution<double>(box.lo[a], box.hi[a])(rng);
    s.x.push_back(p[0]);
    s.y.push_back(p[1]);
    s.z.push_back(p[2]);
    const auto side = [&](int a) { return isocloud_iv_make(p[a], p[a] + (box.hi[a] - box.lo[a]) / 512); };
    s.bx.push_back(side(0));
    s.by.push_back(side(1));
    s.bz.push_back(side(2));
  }
  s.out.resize(points);
  s.bout.resize(points);
  return s;
}

// Items per second of work(), which handles `points` items: the best of 5 windows of about 0.1 s.
template <class F>
double throughput(F&& work) {
  int repeats = 1;
  while (median_seconds(1, work) * repeats < 0.02) repeats *= 2;
  double best = 0;
  for (int window = 0; window < 5; ++window) {
    const double seconds = median_seconds(1, [&] {
      for (int r = 0; r < repeats; ++r) work();
    });
    best = std::max(best, points * repeats / seconds);
  }
  return best;
}

// The emitted C built as a shared library, sound or (for comparison only) without widening.
struct AheadOfTime {
  void* library = nullptr;
  codegen::BatchFn batch = nullptr;
  codegen::IntervalBatchFn interval_batch = nullptr;

  AheadOfTime(const fs::path& c_file, const fs::path& so, bool sound) {
    const std::string command = "cc -std=c99 -O3 -march=native -ffp-contract=off -shared -fPIC" +
                                std::string(sound ? "" : " -DISOCLOUD_IV_UNSOUND_FOR_BENCHMARKS") + " '" +
                                c_file.string() + "' -o '" + so.string() + "' -lm";
    if (std::system(command.c_str()) != 0) throw std::runtime_error("cannot compile " + c_file.string());
    library = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (library == nullptr) throw std::runtime_error(dlerror());
    batch = reinterpret_cast<codegen::BatchFn>(dlsym(library, "f_batch"));
    interval_batch = reinterpret_cast<codegen::IntervalBatchFn>(dlsym(library, "f_interval_batch"));
  }
  ~AheadOfTime() { dlclose(library); }
  AheadOfTime(const AheadOfTime&) = delete;
  AheadOfTime& operator=(const AheadOfTime&) = delete;
};

void measure(const std::string& name, const parser::SurfaceLibrary& library, const fs::path& scratch) {
  const parser::Surface surface = parser::read_surface_file(*library.find(name));
  ir::Graph g;
  const ir::NodeId f = parser::build(surface, g, {});
  const codegen::KernelSet without_mvf{.gradient = true, .interval = true, .mean_value = false};
  const codegen::KernelSet scalar_only{.gradient = false, .interval = false, .mean_value = false};
  // Each compile's result is dropped at once, so that the cache does not serve the next.
  const double compile_ms = 1e3 * median_seconds(5, [&] { codegen::compile(g, f, without_mvf); });
  const double all_ms = 1e3 * median_seconds(3, [&] { codegen::compile(g, f); });
  ir::Differentiator d(g);
  const ir::NodeId k = ir::gaussian_curvature(d, f);
  const double curvature_ms = 1e3 * median_seconds(3, [&] { codegen::compile(g, k, scalar_only); });
  const codegen::KernelSet vectorized{.gradient = true, .interval = true, .mean_value = true, .vectorized_intervals = true};
  const double vectorized_ms = 1e3 * median_seconds(3, [&] { codegen::compile(g, f, vectorized); });
  const auto wide = codegen::compile(g, f, vectorized);
  const auto jit = codegen::compile(g, f);
  const codegen::Kernels& kernels = jit->kernels();

  const fs::path c_file = scratch / (name + ".c");
  codegen::emit(g, f, "f", ir::to_formula(g, f, " "), codegen::EmitFormat::C, c_file);
  const AheadOfTime sound(c_file, scratch / (name + ".so"), true);
  const AheadOfTime unsound(c_file, scratch / (name + "-unsound.so"), false);

  Samples s = samples(surface.box);
  const auto run_batch = [&](codegen::BatchFn fn) {
    return throughput([&] { fn(points, s.x.data(), s.y.data(), s.z.data(), s.out.data()); });
  };
  const auto run_intervals = [&](codegen::IntervalBatchFn fn) {
    return throughput([&] { fn(points, s.bx.data(), s.by.data(), s.bz.data(), s.bout.data()); });
  };
  const double jit_points = run_batch(kernels.batch()), aot_points = run_batch(sound.batch);
  const double jit_boxes = run_intervals(kernels.interval_batch());
  const double aot_boxes = run_intervals(sound.interval_batch), unsound_boxes = run_intervals(unsound.interval_batch);
  const double mvf_boxes = run_intervals(kernels.mean_value_batch());
  const double wide_boxes = run_intervals(wide->kernels().interval_batch());
  const double wide_mvf = run_intervals(wide->kernels().mean_value_batch());
  std::printf("%-18s %7.1f %8.1f %7.1f %9.1f %8.1f %7.2f %8.2f %8.2f %9.2f %8.2f | %7.1f %8.2f %8.2f\n", name.c_str(),
              compile_ms, all_ms, compile_ms + curvature_ms, jit_points / 1e6, aot_points / 1e6, aot_points / jit_points, jit_boxes / 1e6,
              aot_boxes / 1e6, unsound_boxes / 1e6, mvf_boxes / 1e6, vectorized_ms, wide_boxes / 1e6,
              wide_mvf / 1e6);
}

}  // namespace

int run_eval_bench(const parser::SurfaceLibrary& library) {
  const fs::path scratch = fs::temp_directory_path() / ("isocloud-bench-" + std::to_string(getpid()));
  fs::create_directories(scratch);
  std::printf("Compiled evaluators, one thread; M = millions per second; JIT/AOT = JIT batch time over cc -O3 batch time\n");
  std::printf("%-18s %7s %8s %7s %9s %8s %7s %8s %8s %9s %8s | %7s %8s %8s\n", "surface", "JIT ms", "+MVF ms",
              "+K ms", "JIT Mpt/s", "AOT Mpt", "JIT/AOT", "JIT Mbox", "AOT Mbox", "unsound", "MVF Mbox", "vec ms",
              "vec Mbox", "vec MVF");
  for (const std::string& name : comparison_surfaces()) measure(name, library, scratch);
  fs::remove_all(scratch);
  std::printf("JIT ms: compile f's point, batch, gradient and interval kernels; +MVF ms: all of them and the\n"
              "mean-value kernels; +K ms: the first and the point and batch kernels of the Gaussian curvature K.\n"
              "Mpt/s, Mbox: millions of points or boxes per second; boxes are 1/512 of the surface's box.\n"
              "JIT/AOT: JIT batch time over cc -O3 -march=native batch time. 'unsound': the AOT interval kernel\n"
              "without outward widening, to show what soundness costs. vec: the batch interval and mean-value\n"
              "kernels vectorised across boxes (KernelSet::vectorized_intervals, what the engine uses): compile\n"
              "time of all kernels, and throughput.\n");
  return 0;
}

}  // namespace isocloud::bench
