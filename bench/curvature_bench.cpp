// isocloud-bench curvature: where the time of a curvature surface goes,
// formula to PNG: the JIT's compile time per kernel group, then the engine
// and the renderer, as `isocloud render` runs them (2 threads, depth 8).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "commands.h"
#include "isocloud/codegen/compiled.h"
#include "isocloud/codegen/kernels.h"
#include "isocloud/render/image.h"
#include "isocloud/scene/session.h"
#include "timing.h"

namespace isocloud::bench {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct KernelGroup {
  const char* name;
  codegen::KernelSet set;
};

// Each group alone, as the JIT compiles it for the engine (vectorised intervals);
// the point and batch kernels are in every set, so they are timed alone first.
constexpr codegen::KernelSet only(bool gradient, bool interval, bool mean_value, bool vectorized = true) {
  return {.gradient = gradient, .interval = interval, .mean_value = mean_value, .vectorized_intervals = vectorized};
}
const KernelGroup groups[] = {{"point+batch", only(false, false, false)},
                              {"+gradient", only(true, false, false)},
                              {"+interval", only(false, true, false)},
                              {"+mvf", only(false, false, true)},
                              {"+interval(s)", only(false, true, false, false)},
                              {"+mvf(s)", only(false, false, true, false)}};

void breakdown(const parser::SurfaceLibrary& library, const std::string& formula) {
  const std::filesystem::path png =
      std::filesystem::temp_directory_path() / ("isocloud-bench-" + std::to_string(getpid()) + ".png");
  const auto start = std::chrono::steady_clock::now();
  scene::Session session(library, 2);
  scene::Scene scene = scene::scene_of({{"formula", formula}, {}});
  scene::Run run;
  run.depth = 8;
  const ir::NodeId f = session.load(scene.surfaces.front()).plotted;
  const double parsed = seconds_since(start);
  const codegen::KernelSources sources = codegen::kernel_sources(session.graph(), f);
  std::printf("%s\n  parse %.3f s, %zu tape instructions, %zu with the gradient\n", formula.c_str(), parsed,
              sources.value.instructions().size(), sources.with_gradient.instructions().size());
  double alone = 0;
  for (const KernelGroup& g : groups) {
    // Dropped at once, so that compile()'s cache does not serve the next.
    const double s = median_seconds(1, [&] { codegen::compile(session.graph(), f, g.set); });
    if (alone == 0) alone = s;
    std::printf("  compile %-12s %7.3f s\n", g.name, alone == s ? s : s - alone);
  }
  const auto pipeline = std::chrono::steady_clock::now();
  session.functions(f, run.test, run.backend);
  const double compiled = seconds_since(pipeline);
  const scene::CloudResult cloud = session.cloud(scene, run);
  const auto rendering = std::chrono::steady_clock::now();
  render::write_image(session.image(scene, run, scene::View{}).image, png);
  const double rendered = seconds_since(rendering);
  std::printf("  session: compile %.3f s, engine %.3f s (%zu points), render %.3f s, total %.3f s\n", compiled,
              cloud.cloud.stats.seconds, cloud.cloud.points.size(), rendered, parsed + seconds_since(pipeline));
  std::filesystem::remove(png);
}

}  // namespace

int run_curvature_bench(const parser::SurfaceLibrary& library, const std::vector<std::string>& formulas) {
  std::printf("Curvature surfaces formula to PNG: depth 8, 1200x1200, the mvf test, 2 threads (one run each)\n");
  for (const std::string& formula : formulas) breakdown(library, formula);
  return 0;
}

}  // namespace isocloud::bench
