#include "intersection_check.h"

#include <stdexcept>
#include <vector>

#include "scene_options.h"

namespace isocloud::cli {

namespace {

// A run small enough to be cheap that still proves a surface absent from a box.
scene::Run presence_run(const scene::Run& run) {
  scene::Run coarse = run;
  coarse.depth = 5;
  coarse.prune = false;
  coarse.max_points = 1;
  return coarse;
}

}  // namespace

void check_intersections(scene::Session& session, const scene::Scene& scene, const scene::Run& run,
                         const scene::CloudResult& cloud, std::ostream& warnings) {
  if (cloud.cloud.stats.stopped != runtime::StopReason::Finished) return;  // a partial cloud proves nothing
  if (run.region || !run.half_spaces.empty()) return;  // nor does a part of the box: the curve may lie elsewhere
  std::vector<bool> drawn(scene.curves.size(), false);
  for (const runtime::CloudPoint& p : cloud.cloud.points) {
    if (p.kind == runtime::ObjectKind::Curve && p.object < drawn.size()) drawn[p.object] = true;
  }
  for (std::size_t k = 0; k < scene.curves.size(); ++k) {
    if (drawn[k]) continue;
    const scene::SurfaceSource& other = scene.surfaces.at(static_cast<std::size_t>(scene.curves[k].second));
    scene::Scene alone = scene::scene_of(other);
    alone.box = cloud.box;
    const std::string name = other.formula.origin + " '" + other.formula.text + "'";
    const scene::SurfaceSource& first = scene.surfaces.at(static_cast<std::size_t>(scene.curves[k].first));
    if (session.load(other).plotted == session.load(first).plotted)
      throw std::runtime_error(name + " is the surface it meets: they have no curve, they share the whole surface");
    if (session.fresh_cloud(alone, presence_run(run)).points.empty())
      throw std::runtime_error(name + " does not meet the box " + box_text(cloud.box));
    warnings << "isocloud: warning: " << name << " does not meet the surface in the box: no curve drawn\n";
  }
}

}  // namespace isocloud::cli
