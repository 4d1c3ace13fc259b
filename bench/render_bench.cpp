// isocloud-bench render: the renderer's speed on the picture of `isocloud
// render steiner`, on a 2-million-point cloud, and formula to PNG for each of
// the paper's surfaces at depth 9.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "isocloud/render/renderer.h"
#include "isocloud/scene/session.h"
#include "paper_surfaces.h"
#include "timing.h"

namespace isocloud::bench {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The renderer's part of `isocloud render steiner -o s.png` (issue 13): the
// depth 9 cloud drawn as the command draws it, image writing apart.
void render_steiner(const parser::SurfaceLibrary& library) {
  scene::Session session(library, 2);
  const scene::Scene steiner = scene::scene_of({{"surface", "steiner"}, {}});
  const scene::CloudResult result = session.cloud(steiner, scene::Run{});
  const render::Drawing drawing = render::drawing_of(result.cloud, result.box);
  const parser::View& view = session.load(steiner.surfaces.front()).surface.view;
  render::RenderOptions options;
  options.view.azimuth = view.azimuth;
  options.view.elevation = view.elevation;
  options.threads = 2;
  std::printf("Rendering Steiner's surface at depth 9 (%.2f million points) to 1200x1200, 2 threads, no writing\n",
              static_cast<double>(result.cloud.points.size()) / 1e6);
  std::printf("(median of 9 runs; target at most 0.08 s with --aa 1)\n%6s %10s\n", "aa", "seconds");
  for (int aa : {1, 4}) {
    options.antialias = aa;
    std::printf("%6d %10.3f\n", aa, median_seconds(9, [&] { render::render(drawing, options); }));
  }
  std::printf("\n");
}

// A sphere whose cloud at depth 10 has about two million points.
void render_two_million(const parser::SurfaceLibrary& library) {
  scene::Session session(library, 2);
  scene::Scene sphere = scene::scene_of({{"bench", "x^2 + y^2 + z^2 - 0.405"}, {}});
  sphere.box = runtime::Box{};
  scene::Run run;
  run.depth = 10;
  const scene::CloudResult result = session.cloud(sphere, run);
  const runtime::PointCloud& cloud = result.cloud;
  const render::Drawing drawing = render::drawing_of(cloud, result.box);
  std::printf("Rendering %.2f million points to 1200x1200, 2 threads (median of 5 runs; target below 1 s with --aa 4)\n",
              static_cast<double>(cloud.points.size()) / 1e6);
  std::printf("%6s %10s\n", "aa", "seconds");
  for (int aa : {1, 4, 16}) {
    render::RenderOptions options;
    options.antialias = aa;
    options.threads = 2;
    std::printf("%6d %10.3f\n", aa, median_seconds(5, [&] { render::render(drawing, options); }));
  }
}

// Formula to PNG in this process: parse, compile, subdivide, render, write.
void end_to_end(const parser::SurfaceLibrary& library) {
  std::printf("\nFormula to PNG at depth 9, 1200x1200, --aa 1 and 4, the mvf test, 2 threads (one run each)\n");
  std::printf("%-14s %8s %9s %8s %8s %9s %9s\n", "surface", "Mpt", "compile s", "engine s", "render s", "total s", "aa 4 s");
  const std::filesystem::path png = std::filesystem::temp_directory_path() / ("isocloud-bench-" + std::to_string(getpid()) + ".png");
  for (const std::string& name : paper_surfaces()) {
    for (int aa : {1, 4}) {
      const auto start = std::chrono::steady_clock::now();
      scene::Session session(library, 2);
      const scene::Scene surface = scene::scene_of({{"surface", name}, {}});
      const scene::Run run;
      session.functions(session.load(surface.surfaces.front()).plotted, run.test, run.backend);
      const double compiled = seconds_since(start);
      const runtime::PointCloud& cloud = session.cloud(surface, run).cloud;
      const auto rendering = std::chrono::steady_clock::now();
      scene::View view;
      view.antialias = aa;
      render::write_image(session.image(surface, run, view).image, png);
      const double rendered = seconds_since(rendering), total = seconds_since(start);
      if (aa == 1) {
        std::printf("%-14s %8.3f %9.3f %8.3f %8.3f %9.3f", name.c_str(), static_cast<double>(cloud.points.size()) / 1e6,
                    compiled, cloud.stats.seconds, rendered, total);
      } else {
        std::printf(" %9.3f\n", total);
      }
      std::fflush(stdout);
    }
  }
  std::filesystem::remove(png);
}

}  // namespace

int run_render_bench(const parser::SurfaceLibrary& library) {
  render_steiner(library);
  render_two_million(library);
  end_to_end(library);
  return 0;
}

}  // namespace isocloud::bench
