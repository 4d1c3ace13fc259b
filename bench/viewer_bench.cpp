// isocloud-bench viewer: what the viewer's server computes when a page
// opens a surface and zooms 16x: the first cloud at depth 8 and its PLY,
// then the column of the box a 16x zoom looks down (1/16 of the box across,
// the whole box deep) at depth 12, resumed from the kept octree as the
// server does it, beside the same region run from the root.
#include <cstdio>

#include "commands.h"
#include "isocloud/runtime/ply_writer.h"
#include "isocloud/scene/session.h"
#include "timing.h"

namespace isocloud::bench {

namespace {

struct ZoomTarget {
  const char* surface;
  std::optional<std::array<double, 3>> at;  // empty: the base cloud's middle point (in Morton order)
};

constexpr int base_depth = 8, zoom_depth = 12;

// The column around `at` that a view down z, zoomed 16x, sees.
runtime::Box zoom_column(const runtime::Box& box, const std::array<double, 3>& at) {
  runtime::Box column = box;
  for (int a = 0; a < 2; ++a) {
    const double half = (box.hi[a] - box.lo[a]) / 32;
    column.lo[a] = at[a] - half;
    column.hi[a] = at[a] + half;
  }
  return column;
}

}  // namespace

int run_viewer_bench(const parser::SurfaceLibrary& library) {
  const ZoomTarget targets[] = {{"steiner", std::array<double, 3>{0, 0, 0.5}}, {"chmutov8", std::nullopt}, {"boy", std::nullopt}};
  std::printf("isocloud-bench viewer: the server's work for a page, 2 threads\n\n");
  std::printf("%-10s | %9s %9s %8s %9s | %9s %11s %9s %7s\n", "surface", "points d8", "engine ms", "PLY MB",
              "encode ms", "zoom pts", "resumed ms", "fresh ms", "ratio");
  for (const ZoomTarget& t : targets) {
    scene::Session session(library, 2);
    const scene::Scene scene = scene::scene_of({{"formula", t.surface}, {}});
    scene::Run run;
    run.depth = base_depth;
    const scene::CloudResult base = session.cloud(scene, run);
    std::string ply;
    const double encode = median_seconds(3, [&] { ply = runtime::ply_bytes(base.cloud.points); });
    const runtime::CloudPoint& middle = base.cloud.points[base.cloud.points.size() / 2];
    const std::array<double, 3> at = t.at ? *t.at : std::array<double, 3>{middle.position[0], middle.position[1], middle.position[2]};
    scene::Run zoom = run;
    zoom.depth = zoom_depth;
    zoom.region = zoom_column(base.box, at);
    std::size_t zoom_points = 0;
    const double resumed = median_seconds(3, [&] {
      session.cloud(scene, run);  // the base cloud is kept again, as the page's first request left it
      zoom_points = session.fresh_cloud(scene, zoom).points.size();
    });
    scene::Session cold(library, 2);
    cold.functions(cold.load(scene.surfaces.front()).plotted, zoom.test, zoom.backend);
    const double fresh = median_seconds(3, [&] { cold.fresh_cloud(scene, zoom); });
    std::printf("%-10s | %9zu %9.1f %8.1f %9.1f | %9zu %11.1f %9.1f %7.2f\n", t.surface, base.cloud.points.size(),
                1000 * base.cloud.stats.seconds, static_cast<double>(ply.size()) / 1e6, 1000 * encode, zoom_points,
                1000 * resumed, 1000 * fresh, fresh / resumed);
  }
  std::printf("\nzoom: depth %d on the column 1/16 of the box across (whole box deep) around the point; steiner's is\n"
              "(0,0,0.5) on its z-axis ray, the others' the depth-8 cloud's middle point. resumed: from the kept\n"
              "depth-%d octree (Session, as isocloud view serves it); fresh: the same region from the root.\n",
              zoom_depth, base_depth);
  return 0;
}

}  // namespace isocloud::bench
