// isocloud-bench eval: the compiled evaluators per paper surface: JIT compile
// time, batch point and interval throughput, the cost of sound rounding, and
// the JIT's batch time against the same kernels compiled ahead of time by the
// system compiler (-O3 -march=native -ffp-contract=off), measured side by side;
// and the polynomial kernels against hand-written Horner C (issue 13).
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

// How the emitted C is built for the comparisons: the way it is meant to be,
// ahead of time for this machine (it calls fma() where it fuses).
const std::string emitted_c_flags = "-std=c99 -O3 -march=native -ffp-contract=off";

struct Samples {
  std::vector<double> x, y, z, out;
  std::vector<isocloud_interval> bx, by, bz, bout, parts;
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
  s.parts.resize(5 * points);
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

// A C file built as a shared library by cc with `flags`, and its f_batch and
// f_interval_batch (null where it has none).
struct AheadOfTime {
  void* library = nullptr;
  codegen::BatchFn batch = nullptr;
  codegen::IntervalBatchFn interval_batch = nullptr;

  AheadOfTime(const fs::path& c_file, const fs::path& so, const std::string& flags) {
    const std::string command = "cc " + flags + " -shared -fPIC '" + c_file.string() + "' -o '" + so.string() + "' -lm";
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
  const codegen::KernelSet vectorized{.gradient = true, .interval = true, .mean_value = true, .vectorized_intervals = true,
                                      .mean_value_parts = true};
  const double vectorized_ms = 1e3 * median_seconds(3, [&] { codegen::compile(g, f, vectorized); });
  const auto wide = codegen::compile(g, f, vectorized);
  const auto jit = codegen::compile(g, f);
  const codegen::Kernels& kernels = jit->kernels();

  const fs::path c_file = scratch / (name + ".c");
  codegen::emit(g, f, "f", ir::to_formula(g, f, " "), codegen::EmitFormat::C, c_file);
  const AheadOfTime sound(c_file, scratch / (name + ".so"), emitted_c_flags);
  const AheadOfTime unsound(c_file, scratch / (name + "-unsound.so"), emitted_c_flags + " -DISOCLOUD_IV_UNSOUND_FOR_BENCHMARKS");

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
  const double wide_parts =
      throughput([&] { wide->kernels().mean_value_parts()(points, s.bx.data(), s.by.data(), s.bz.data(), s.parts.data()); });
  std::printf("%-18s %7.1f %8.1f %7.1f %9.1f %8.1f %7.2f %8.2f %8.2f %9.2f %8.2f | %7.1f %8.2f %8.2f %9.2f\n", name.c_str(),
              compile_ms, all_ms, compile_ms + curvature_ms, jit_points / 1e6, aot_points / 1e6, aot_points / jit_points, jit_boxes / 1e6,
              aot_boxes / 1e6, unsound_boxes / 1e6, mvf_boxes / 1e6, vectorized_ms, wide_boxes / 1e6,
              wide_mvf / 1e6, wide_parts / 1e6);
}

// T_8 + T_8 + T_8 written by hand in Horner form in x^2: the target of issue 13.
constexpr const char* hand_written_chebyshev = R"(#include <stddef.h>
static double t8(double x) {
  const double s = x * x;
  return (((128 * s - 256) * s + 160) * s - 32) * s + 1;
}
void f_batch(size_t n, const double *restrict x, const double *restrict y, const double *restrict z,
             double *restrict out) {
  for (size_t i = 0; i < n; ++i) out[i] = t8(x[i]) + t8(y[i]) + t8(z[i]);
}
)";

// The batch kernel of T(8,x) + T(8,y) + T(8,z) from the JIT and from emitted
// C, against the hand-written Horner C built by cc -O3 -march=native (which
// contracts it into fused multiply-adds), measured side by side; then the
// point and batch throughput of polynomial library surfaces.
void measure_polynomials(const parser::SurfaceLibrary& library, const fs::path& scratch) {
  ir::Graph g;
  const ir::NodeId t8 = g.add(g.add(g.chebyshev(8, g.x()), g.chebyshev(8, g.y())), g.chebyshev(8, g.z()));
  const auto jit = codegen::compile(g, t8);
  const fs::path emitted = scratch / "t8.c", hand = scratch / "t8-hand.c";
  codegen::emit(g, t8, "f", ir::to_formula(g, t8, " "), codegen::EmitFormat::C, emitted);
  std::FILE* file = std::fopen(hand.c_str(), "w");
  if (file == nullptr || std::fputs(hand_written_chebyshev, file) < 0 || std::fclose(file) != 0)
    throw std::runtime_error("cannot write " + hand.string());
  const AheadOfTime so(emitted, scratch / "t8.so", emitted_c_flags), by_hand(hand, scratch / "t8-hand.so", "-O3 -march=native");
  Samples s = samples(parser::Box{{-1, -1, -1}, {1, 1, 1}});
  const auto run_batch = [&](codegen::BatchFn fn) {
    return throughput([&] { fn(points, s.x.data(), s.y.data(), s.z.data(), s.out.data()); });
  };
  const double hand_rate = run_batch(by_hand.batch), jit_rate = run_batch(jit->kernels().batch());
  const double so_rate = run_batch(so.batch);
  std::printf("\nT(8,x) + T(8,y) + T(8,z), batch kernel, Mpt/s; time over hand-written Horner C's (target <= 1.2)\n");
  std::printf("%-22s %9s %9s %9s %9s %9s %s\n", "", "hand C", "JIT", "emitted", "JIT/hand", "emit/hand", "target");
  std::printf("%-22s %9.1f %9.1f %9.1f %9.2f %9.2f %s\n", "T8 sum", hand_rate / 1e6, jit_rate / 1e6, so_rate / 1e6,
              hand_rate / jit_rate, hand_rate / so_rate,
              hand_rate / jit_rate <= 1.2 && hand_rate / so_rate <= 1.2 ? "1.2: met" : "1.2: NOT met");
  std::printf("\nPolynomial surfaces, JIT, Mpt/s (point: the point kernel called per point)\n");
  std::printf("%-22s %9s %9s %9s\n", "surface", "point", "batch", "emitted");
  for (const char* name : {"chmutov8", "chmutov8-expanded", "chmutov14-expanded", "barth", "steiner"}) {
    const parser::Surface surface = parser::read_surface_file(*library.find(name));
    const ir::NodeId f = parser::build(surface, g, {});
    const auto compiled = codegen::compile(g, f);
    const fs::path c_file = scratch / (std::string(name) + "-poly.c");
    codegen::emit(g, f, "f", ir::to_formula(g, f, " "), codegen::EmitFormat::C, c_file);
    const AheadOfTime built(c_file, scratch / (std::string(name) + "-poly.so"), emitted_c_flags);
    Samples p = samples(surface.box);
    const codegen::PointFn point = compiled->kernels().point();
    const double point_rate = throughput([&] {
      for (std::size_t i = 0; i < points; ++i) p.out[i] = point(p.x[i], p.y[i], p.z[i]);
    });
    const auto batch_rate = [&](codegen::BatchFn fn) {
      return throughput([&] { fn(points, p.x.data(), p.y.data(), p.z.data(), p.out.data()); });
    };
    std::printf("%-22s %9.1f %9.1f %9.1f\n", name, point_rate / 1e6, batch_rate(compiled->kernels().batch()) / 1e6,
                batch_rate(built.batch) / 1e6);
  }
}

}  // namespace

int run_eval_bench(const parser::SurfaceLibrary& library) {
  const fs::path scratch = fs::temp_directory_path() / ("isocloud-bench-" + std::to_string(getpid()));
  fs::create_directories(scratch);
  std::printf("Compiled evaluators, one thread; M = millions per second; JIT/AOT = JIT batch time over cc -O3 batch time\n");
  std::printf("%-18s %7s %8s %7s %9s %8s %7s %8s %8s %9s %8s | %7s %8s %8s %9s\n", "surface", "JIT ms", "+MVF ms",
              "+K ms", "JIT Mpt/s", "AOT Mpt", "JIT/AOT", "JIT Mbox", "AOT Mbox", "unsound", "MVF Mbox", "vec ms",
              "vec Mbox", "vec MVF", "vec parts");
  for (const std::string& name : comparison_surfaces()) measure(name, library, scratch);
  std::printf("JIT ms: compile f's point, batch, gradient and interval kernels; +MVF ms: all of them and the\n"
              "mean-value kernels; +K ms: the first and the point and batch kernels of the Gaussian curvature K.\n"
              "Mpt/s, Mbox: millions of points or boxes per second; boxes are 1/512 of the surface's box.\n"
              "JIT/AOT: JIT batch time over cc -O3 -march=native batch time. 'unsound': the AOT interval kernel\n"
              "without outward widening, to show what soundness costs. vec: the batch interval and mean-value\n"
              "kernels vectorised across boxes (KernelSet::vectorized_intervals): compile time of all kernels\n"
              "(the mean-value pair and the parts kernel both; the engine builds only the parts), and throughput;\n"
              "parts: the mean-value form with what it is built from (KernelSet::mean_value_parts).\n");
  measure_polynomials(library, scratch);
  fs::remove_all(scratch);
  return 0;
}

}  // namespace isocloud::bench
