// isocloud-bench raycast: the paper's Table IV, point subdivision with
// pruning against interval ray casting, at 1200 x 1200 on 2 threads, with
// the share of pixels where the two pictures' foregrounds disagree.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "commands.h"
#include "isocloud/render/ray_roots.h"
#include "isocloud/scene/session.h"

namespace isocloud::bench {

namespace {

struct TableFourRow {
  const char* surface;
  int depth;
  double eps;
  double paper_pruning, paper_raycasting;  // seconds on the paper's GPU; NaN: not in the table
};

constexpr double not_in_paper = std::numeric_limits<double>::quiet_NaN();

const TableFourRow table_four[] = {
    {"mitre", 10, 1e-9, 0.64, 0.19},          {"cyclide", 9, 1e-9, 1.20, 0.76},
    {"supertoroid", 10, 1e-10, 1.57, 0.6},    {"barth", 9, 1e-12, 3.91, 1.78},
    {"boy", 10, 1e-16, 1.87, 4.60},           {"bohemian-star", 10, 1e-16, 101, 74},
    {"chmutov8", 9, 1e-14, 76, 28.49},        {"chmutov14", 9, 1e-16, 104, 473},
    // Not in Table IV: the rays of Figs. 23c-d, which ray casting cannot see.
    {"steiner", 9, 1e-9, not_in_paper, not_in_paper},
};

bool covered(const render::Image& image, std::size_t i) { return image.rgba[4 * i + 3] > 0; }

bool singular(const render::Image& image, std::size_t i, const render::Rgb& colour) {
  const float* p = &image.rgba[4 * i];
  return p[0] == colour.r && p[1] == colour.g && p[2] == colour.b;
}

struct Disagreement {
  double all = 0, regular = 0;  // shares of the union of foregrounds; regular: the points' singular pixels left out
};

Disagreement disagreement(const render::Image& points, const render::Image& rays, const render::Rgb& singular_colour) {
  std::size_t differ = 0, either = 0, differ_regular = 0, either_regular = 0;
  for (std::size_t i = 0; i < points.rgba.size() / 4; ++i) {
    const bool p = covered(points, i), r = covered(rays, i);
    const bool one_dimensional = singular(points, i, singular_colour);
    differ += p != r;
    either += p || r;
    differ_regular += !one_dimensional && p != r;
    either_regular += !one_dimensional && (p || r);
  }
  const auto share = [](std::size_t a, std::size_t b) { return b == 0 ? 0.0 : static_cast<double>(a) / static_cast<double>(b); };
  return {share(differ, either), share(differ_regular, either_regular)};
}

std::string paper(double seconds) {
  if (std::isnan(seconds)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", seconds);
  return text;
}

void measure(const parser::SurfaceLibrary& library, const TableFourRow& row) {
  scene::Session session(library, 2);
  const scene::Scene scene = scene::scene_of({{"formula", row.surface}, {}});
  scene::Run run;
  run.depth = row.depth;
  scene::View view;
  view.framing = render::Framing::Box;  // one camera for both pictures
  const scene::ImageResult points = session.image(scene, run, view);
  const double point_seconds = points.cloud.stats.seconds + points.seconds;
  const render::Image point_image = points.image;
  view.antialias = 4;
  const double point_aa_seconds = points.cloud.stats.seconds + session.image(scene, run, view).seconds;  // the kept cloud re-splatted
  view.antialias = 1;
  view.renderer = scene::Renderer::Raycast;
  view.eps = row.eps;
  const scene::ImageResult rays = session.image(scene, run, view);
  const render::Image ray_image = rays.image;
  const render::RayStats one = *rays.rays;
  const double ray_seconds = rays.seconds;
  view.antialias = 4;
  const scene::ImageResult antialiased = session.image(scene, run, view);
  const Disagreement d = disagreement(point_image, ray_image, view.singular);
  const runtime::Box box = session.box_of(scene, run);
  const double diagonal = std::hypot(box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], box.hi[2] - box.lo[2]);
  std::printf("%-14s %5d %7.0e %8.1e %9.2f %7s %9.2f %9.2f %7s %9.2f %7.1f%% %7.1f%% %8.1f %6zu\n", row.surface, row.depth,
              row.eps, render::root_resolution(row.eps, diagonal), point_seconds, paper(row.paper_pruning).c_str(),
              point_aa_seconds, ray_seconds, paper(row.paper_raycasting).c_str(),
              antialiased.seconds, 100 * d.all, 100 * d.regular,
              static_cast<double>(one.work.segments) / static_cast<double>(one.rays), one.work.at_limit);
  std::fflush(stdout);
}

}  // namespace

int run_raycast_bench(const parser::SurfaceLibrary& library, const std::vector<std::string>& only) {
  std::printf("Table IV: point subdivision with pruning (engine + render) against interval ray casting, seconds,\n"
              "1200x1200, 2 threads, --frame box, beside the paper's GPU figures; compiling excluded from both\n");
  std::printf("%-14s %5s %7s %8s %9s %7s %9s %9s %7s %9s %8s %8s %8s %6s\n", "surface", "depth", "eps", "eps used", "points",
              "paper", "pts aa4", "rays", "paper", "rays aa4", "differ", "differ*", "seg/ray", "limit");
  for (const TableFourRow& row : table_four) {
    if (!only.empty() && std::find(only.begin(), only.end(), row.surface) == only.end()) continue;
    measure(library, row);
  }
  std::printf("eps used: the width roots are isolated to on the longest ray in the box, eps raised to 8 units in the\n"
              "last place of the ray's length where eps is finer (render/ray_roots.h, root_resolution).\n");
  std::printf("differ: pixels where one picture's foreground is and the other's is not, over their union; differ*: the\n"
              "same without the points' singular pixels (rays, cusps, isolated points: ray casting cannot see them).\n"
              "seg/ray: enclosures evaluated per ray (one ray per pixel); limit: rays stopped at the work limit.\n");
  return 0;
}

}  // namespace isocloud::bench
