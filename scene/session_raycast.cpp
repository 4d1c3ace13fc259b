// The ray-cast stage of a Session (View::renderer): the shown surfaces ray
// cast in the scene's box, each pass's hits drawn as cloud points are.
#include <algorithm>
#include <cmath>

#include "isocloud/scene/session.h"

#include "ray_frames.h"
#include "session_state.h"

namespace isocloud::scene {

std::shared_ptr<const codegen::Evaluator> Session::ray_evaluator(ir::NodeId f, codegen::Backend backend) {
  auto& kept = state_->ray_evaluators[{f, backend}];
  if (!kept) {
    const codegen::KernelSet set{.gradient = true, .interval = false, .mean_value = false, .vectorized_intervals = true, .ray = true};
    kept = codegen::make_evaluator(state_->graph, f, set, backend);
  }
  return kept;
}

namespace {

runtime::Box intersection(const runtime::Box& a, const runtime::Box& b) {
  runtime::Box r;
  for (std::size_t k = 0; k < 3; ++k) {
    r.lo[k] = std::max(a.lo[k], b.lo[k]);
    r.hi[k] = std::min(a.hi[k], b.hi[k]);
  }
  return r;
}

}  // namespace

// The clip and colour field of a ray-cast scene, compiled for its hits. Made
// before drawn() works on the coarse cloud, so that the evaluators it asks
// for are these, kept alive, not compiled a second time.
HitFields Session::hit_fields(const Scene& scene, const Run& run, const CloudResult& cloud) {
  const LoadedSurface& surface = load(scene.surfaces.front());
  const codegen::KernelSet values{.gradient = false, .interval = false, .mean_value = false};
  HitFields fields;
  fields.box = cloud.box;
  if (scene.clip) {
    const ir::NodeId clip = field_expression(state_->graph, state_->library, surface.root, *scene.clip);
    fields.clip = codegen::make_evaluator(state_->graph, clip, {.gradient = true, .interval = false, .mean_value = false}, run.backend);
  }
  fields.clip_box = scene.clip_box;
  fields.band = std::ldexp(largest_side(cloud.box), -run.depth);
  if (scene.color_by) {
    const ir::NodeId field = field_expression(state_->graph, state_->library, surface.root, *scene.color_by);
    fields.color = codegen::make_evaluator(state_->graph, field, values, run.backend);
  }
  fields.surface = functions(surface.plotted, runtime::ExclusionTest::Interval, run.backend).batch;
  fields.threads = state_->threads;
  return fields;
}

// The shown surfaces ray cast in the scene's box. A coarse cloud places the
// camera, and gives the colour field's range and the contours' levels.
ImageResult Session::ray_cast_image(const Scene& scene, const Run& run, const View& view) {
  if (!scene.curves.empty())
    throw std::invalid_argument("ray casting draws surfaces, not the curves where they meet: --intersect needs --renderer points");
  if (scene.explode) throw std::invalid_argument("an exploded view needs --renderer points");
  if (!(view.eps > 0) || !std::isfinite(view.eps)) throw std::invalid_argument("eps must be a positive number");
  Run coarse = run;
  coarse.depth = std::min(run.depth, ray_framing_depth);
  coarse.test = runtime::ExclusionTest::Interval;  // no mean-value kernels to compile for a cloud this coarse (hit_fields too)
  coarse.max_points = runtime::default_point_budget;  // whole, or the camera would frame a fragment
  const CloudResult cloud = memoised_cloud(true, scene, coarse);
  std::optional<State::KeptImage>& kept = state_->image;
  if (kept && cloud.reused && kept->scene == scene && kept->run == run && kept->view == view)
    return {kept->image, cloud.cloud, true, 0, kept->field_range, kept->rays};

  render::RayCasting casting;
  const std::size_t shown = std::min(scene.shown, scene.surfaces.size());
  for (std::size_t i = 0; i < shown; ++i) casting.surfaces.push_back(ray_evaluator(load(scene.surfaces[i]).plotted, run.backend));
  HitFields fields = hit_fields(scene, run, cloud);
  const auto start = std::chrono::steady_clock::now();  // after compiling, as for the engine's time
  const Drawn& d = drawn(scene, coarse, cloud);
  fields.field_range = d.field_range;
  fields.contours = d.contours;
  for (render::ContourLines& lines : fields.contours) lines.nodes.clear();
  casting.box = scene.clip_box ? intersection(cloud.box, *scene.clip_box) : cloud.box;
  casting.search.eps = view.eps;
  casting.hit_depth = run.depth;
  casting.cancel = state_->cancel;
  if (state_->progress) casting.progress = [this](double fraction) { state_->progress(Stage::Raycast, fraction); };
  if (fields.clip) casting.search.keep = [c = fields.clip](const glm::dvec3& p) { return c->point(p.x, p.y, p.z) <= 0; };
  // Framed on the coarse points the clipping keeps, as the point renderer frames its shown points.
  render::Drawing coarse_drawing = render::drawing_of(cloud.cloud.points, cloud.box);
  coarse_drawing.marks = d.marks;
  const runtime::Box framed = render::framed_box(coarse_drawing, render::Framing::Points);
  RayFrames frames(std::move(casting), framed, std::move(fields), view.antialias);
  render::Image image = render::render(frames, render_options(scene, view, d));
  kept.reset();
  kept.emplace(State::KeptImage{scene, run, view, std::move(image), d.field_range, frames.stats()});
  return {kept->image, cloud.cloud, cloud.reused, seconds_since(start), d.field_range, frames.stats()};
}

}  // namespace isocloud::scene
