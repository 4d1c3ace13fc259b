#include "isocloud/scene/session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <unordered_map>

#include <tbb/task_arena.h>

#include "isocloud/ir/curvature.h"
#include "isocloud/ir/derivative.h"
#include "isocloud/ir/sign_form.h"
#include "isocloud/parser/parser.h"
#include "isocloud/render/renderer.h"
#include "isocloud/scene/box_fitting.h"
#include "isocloud/scene/contour_levels.h"
#include "isocloud/scene/contour_nodes.h"
#include "isocloud/scene/point_fields.h"

#include "exploded.h"
#include "session_state.h"

namespace isocloud::scene {

namespace {

// The part of a scene that decides its point cloud.
Scene geometry_of(const Scene& scene) {
  Scene g = scene;
  g.color_by.reset();
  g.clip.reset();
  g.clip_box.reset();
  g.explode.reset();
  g.contours.clear();
  return g;
}

}  // namespace

double largest_side(const runtime::Box& box) {
  return std::max({box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], box.hi[2] - box.lo[2]});
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Session::Session(parser::SurfaceLibrary library, int threads)
    : state_(std::make_unique<State>(std::move(library), threads)) {}

Session::~Session() = default;

void Session::set_progress(std::function<void(Stage, double)> progress) { state_->progress = std::move(progress); }
void Session::set_cancel_flag(const std::atomic<bool>* flag) { state_->cancel = flag; }
const parser::SurfaceLibrary& Session::library() const { return state_->library; }
ir::Graph& Session::graph() { return state_->graph; }
int Session::threads() const { return state_->threads; }

void Session::set_threads(int threads) {
  state_->threads = State::pool_size(threads);
}

std::optional<CloudResult> Session::kept_cloud() const {
  if (!state_->cloud) return std::nullopt;
  return CloudResult{state_->cloud->cloud, state_->cloud->box, true};
}

const LoadedSurface& Session::load(const SurfaceSource& source) {
  if (const auto found = state_->loaded.find(source); found != state_->loaded.end()) return found->second;
  std::vector<parser::Override> overrides;
  for (const std::string& define : source.defines) overrides.push_back(parser::parse_override(define));
  LoadedSurface loaded;
  loaded.surface = parser::resolve_surface(source.formula.text, state_->library, overrides);
  // A formula's errors name where it was typed (the parser calls every typed formula "formula").
  if (loaded.surface.name.empty() && loaded.surface.text->origin != source.formula.origin)
    loaded.surface.text = parser::make_source(source.formula.origin, loaded.surface.text->text);
  loaded.root = parser::build(loaded.surface, state_->graph, overrides, &state_->library);
  loaded.plotted = ir::sign_form(state_->graph, loaded.root);
  return state_->loaded.emplace(source, std::move(loaded)).first->second;
}

const runtime::SurfaceFunctions& Session::functions(ir::NodeId f, runtime::ExclusionTest test, codegen::Backend backend) {
  const State::FunctionsKey key{f, test, backend};
  if (const auto found = state_->compiled.find(key); found != state_->compiled.end()) return found->second;
  runtime::SurfaceFunctions compiled = runtime::compile_surface(state_->graph, f, test, backend);
  return state_->compiled.emplace(key, std::move(compiled)).first->second;
}

runtime::Box Session::box_of(const Scene& scene, const Run& run) {
  if (scene.box) return *scene.box;
  if (scene.surfaces.empty()) throw std::invalid_argument("the scene has no surface");
  const LoadedSurface& surface = load(scene.surfaces.front());
  const runtime::Box box{surface.surface.box.lo, surface.surface.box.hi};
  if (!surface.surface.box_from_named_surface) return box;
  return fitted_box(functions(surface.plotted, run.test, run.backend), box);
}

runtime::PointCloud Session::fresh_cloud(const Scene& scene, const Run& run) { return generate_cloud(scene, run, box_of(scene, run)); }

// The octree of the kept whole-box cloud, where a region's cloud can resume
// it (runtime::resume): the same geometry (one surface) and box, a run alike
// but for a depth at least two below the region's, finished.
const runtime::KeptOctree* Session::resumable_octree(const Scene& scene, const Run& run, const runtime::Box& box) const {
  const std::optional<State::KeptCloud>& kept = state_->cloud;
  if ((!run.region && run.half_spaces.empty()) || !kept || kept->run.region || !kept->run.half_spaces.empty() || !(kept->box == box) || kept->geometry != geometry_of(scene)) return nullptr;
  if (scene.surfaces.size() != 1 || !scene.curves.empty()) return nullptr;
  const Run& k = kept->run;
  const bool alike = k.test == run.test && k.prune == run.prune && k.render_point == run.render_point &&
                     k.closeness == run.closeness && k.backend == run.backend;
  const runtime::PointCloud& c = kept->cloud;
  if (!alike || c.stats.stopped != runtime::StopReason::Finished || run.depth < c.octree.depth + 2) return nullptr;
  return &c.octree;
}

runtime::EngineOptions Session::engine_options(const Run& run, const runtime::Box& box) const {
  runtime::EngineOptions options;
  options.box = box;
  options.region = run.region;
  options.half_spaces = run.half_spaces;
  options.depth = run.depth;
  options.prune = run.prune;
  options.render_point = run.render_point;
  options.closeness = run.closeness;
  options.max_points = run.max_points;
  options.threads = state_->threads;
  options.cancel = state_->cancel;
  if (state_->progress) options.progress = [this](double fraction) { state_->progress(Stage::Subdivide, fraction); };
  return options;
}

runtime::PointCloud Session::generate_cloud(const Scene& scene, const Run& run, const runtime::Box& box) {
  const runtime::KeptOctree* resumed = resumable_octree(scene, run, box);
  runtime::EngineOptions options = engine_options(run, box);
  const auto surface = [&](int i) -> const runtime::SurfaceFunctions& {
    if (i < 0 || static_cast<std::size_t>(i) >= scene.surfaces.size())
      throw std::invalid_argument("a curve names surface " + std::to_string(i) + ", which the scene does not have");
    return functions(load(scene.surfaces[static_cast<std::size_t>(i)]).plotted, run.test, run.backend);
  };
  // A point's object is a byte.
  if (scene.surfaces.size() > 256 || scene.curves.size() > 256)
    throw std::invalid_argument("a scene has at most 256 surfaces and 256 curves");
  // Every surface compiled first, so that a bad one fails before any engine runs.
  for (std::size_t i = 0; i < scene.surfaces.size(); ++i) surface(static_cast<int>(i));
  const auto generate = [&](const runtime::ImplicitSet& set) {
    runtime::PointCloud part = resumed ? runtime::resume(set, *resumed, options) : runtime::generate(set, options);
    if (part.stats.stopped == runtime::StopReason::Cancelled) throw Cancelled();
    return part;
  };
  runtime::PointCloud cloud = generate({{surface(0)}, runtime::ObjectKind::Surface, 0});
  // The point budget is the whole cloud's: each later run gets what is left of it.
  const auto append = [&](const runtime::ImplicitSet& set) {
    if (cloud.stats.stopped != runtime::StopReason::Finished) return;
    options.max_points = run.max_points - std::min(run.max_points, cloud.points.size());
    const runtime::PointCloud part = options.max_points > 0 ? generate(set) : runtime::PointCloud{};
    cloud.points.insert(cloud.points.end(), part.points.begin(), part.points.end());
    cloud.stats.seconds += part.stats.seconds;
    cloud.stats.stopped = options.max_points > 0 ? part.stats.stopped : runtime::StopReason::PointBudget;
  };
  // The other shown surfaces and each curve are runs of their own, their points after the first surface's.
  const std::size_t shown = std::min(scene.shown, scene.surfaces.size());
  for (std::size_t i = 1; i < shown; ++i)
    append({{surface(static_cast<int>(i))}, runtime::ObjectKind::Surface, static_cast<std::uint8_t>(i)});
  for (std::size_t k = 0; k < scene.curves.size(); ++k) {
    const auto [i, j] = scene.curves[k];
    append({{surface(i), surface(j)}, runtime::ObjectKind::Curve, static_cast<std::uint8_t>(k)});
  }
  return cloud;
}

CloudResult Session::cloud(const Scene& scene, const Run& run) { return memoised_cloud(false, scene, run); }

CloudResult Session::memoised_cloud(bool framing, const Scene& scene, const Run& run) {
  Scene geometry = geometry_of(scene);
  const bool part = run.region || !run.half_spaces.empty();
  std::optional<State::KeptCloud>& kept = framing ? state_->framing_cloud : part ? state_->region_cloud : state_->cloud;
  if (kept && kept->geometry == geometry && kept->run == run) return {kept->cloud, kept->box, true};
  const runtime::Box box = box_of(scene, run);
  runtime::PointCloud computed = generate_cloud(scene, run, box);
  state_->drawn.reset();
  state_->image.reset();
  kept.reset();  // the old cloud goes before the next is kept
  kept.emplace(State::KeptCloud{std::move(geometry), run, box, std::move(computed)});
  return {kept->cloud, kept->box, false};
}

ir::NodeId field_expression(ir::Graph& graph, const parser::SurfaceLibrary& library, ir::NodeId f, const Expression& field) {
  ir::Differentiator d(graph);
  if (field.text == "gauss") return ir::gaussian_curvature(d, f);
  if (field.text == "mean") return ir::mean_curvature(d, f);
  parser::Environment environment;
  environment.library = &library;
  return parser::parse_formula(graph, parser::make_source(field.origin, field.text), environment);
}

namespace {

// A contour's field: a library surface or .surf file's formula, or else
// what field_expression makes of it.
ir::NodeId contour_expression(ir::Graph& graph, const parser::SurfaceLibrary& library, ir::NodeId f, const Expression& field) {
  const std::string& t = field.text;
  if (library.find(t) || (t.size() > 5 && t.ends_with(".surf")))
    return parser::build(parser::resolve_surface(t, library, {}), graph, {}, &library);
  return field_expression(graph, library, f, field);
}

bool is_curvature(const Expression& field) { return field.text == "gauss" || field.text == "mean"; }

}  // namespace

render::ViewOptions camera_of(const View& v, const parser::View& surface_view) {
  render::ViewOptions c;
  c.width = v.width;
  c.height = v.height;
  c.azimuth = v.direction ? (*v.direction)[0] : surface_view.azimuth;
  c.elevation = v.direction ? (*v.direction)[1] : surface_view.elevation;
  c.look_from = v.look_from;
  c.look_at = v.look_at;
  c.orthographic = v.orthographic;
  c.fov = v.fov;
  c.distance = v.distance;
  c.framing = v.framing;
  return c;
}

render::Shading shading_of(const View& v) {
  render::Shading s;
  s.front = v.front;
  s.back = v.back;
  s.singular = v.singular;
  s.curve = v.curve;
  s.background = v.background;
  s.other_front = v.show_front;
  s.other_back = v.show_back;
  return s;
}

// What is drawn of the cloud, kept while the scene and run stay the same:
// the clipping marks and the colour field at every point.
const Session::Drawn& Session::drawn(const Scene& scene, const Run& run, const CloudResult& cloud) {
  std::optional<Drawn>& kept = state_->drawn;
  if (kept && cloud.reused && kept->scene == scene && kept->run == run) return *kept;
  const LoadedSurface& surface = load(scene.surfaces.front());
  Drawn d{scene, run, {}, {}, 0, {}, {}};
  const runtime::PointList& points = cloud.cloud.points;
  Clipping clipping;
  if (scene.clip) clipping.surface = field_expression(state_->graph, state_->library, surface.root, *scene.clip);
  clipping.box = scene.clip_box;
  const double band = std::ldexp(largest_side(cloud.box), -run.depth);
  if (clipping.surface || clipping.box) d.marks = clip_marks(state_->graph, clipping, points, band, run.backend, state_->threads);
  if (scene.color_by) {
    const ir::NodeId field = field_expression(state_->graph, state_->library, surface.root, *scene.color_by);
    d.field = evaluate_at_points(state_->graph, field, points, run.backend, state_->threads);
    // The field colours the first surface alone; its range is that surface's.
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (points[i].kind != runtime::ObjectKind::Surface || points[i].object != 0) d.field[i] = std::nanf("");
    }
    d.field_range = scene.color_range ? *scene.color_range : symmetric_range(d.field);
  }
  d.contours = contour_lines(scene, run, cloud);
  if (scene.explode && clipping.surface) {
    const ExplodedSide side = explode_side(state_->graph, *clipping.surface, clipping.box, points, d.marks, band,
                                           *scene.explode, run.backend, state_->threads);
    d.points = points;
    d.points.insert(d.points.end(), side.points.begin(), side.points.end());
    d.marks.insert(d.marks.end(), side.marks.begin(), side.marks.end());
    // The moved copies carry the fields of the points they were copied from.
    for (render::ContourLines& lines : d.contours) {
      lines.moved_from = points.size();
      lines.moved_by = side.shift;
    }
    for (std::size_t i : side.from) {
      if (!d.field.empty()) d.field.push_back(d.field[i]);
      for (render::ContourLines& lines : d.contours) {
        if (!lines.nodes.empty()) lines.nodes.push_back(lines.nodes[i]);
      }
    }
  }
  kept.reset();
  return kept.emplace(std::move(d));
}

FieldResult Session::color_field(const Scene& scene, const Run& run) {
  if (!scene.color_by) throw std::invalid_argument("the scene colours by no field");
  const Drawn& d = drawn(scene, run, cloud(scene, run));
  return {d.field, d.field_range};
}

std::vector<ir::NodeId> Session::contour_fields(const Scene& scene) {
  const ir::NodeId f = load(scene.surfaces.front()).root;
  std::vector<ir::NodeId> fields;
  for (const Contour& c : scene.contours) fields.push_back(contour_expression(state_->graph, state_->library, f, c.field));
  return fields;
}

// Each contour's g compiled, its levels chosen on the cloud's surface
// points, and in object space its node fields.
std::vector<render::ContourLines> Session::contour_lines(const Scene& scene, const Run& run, const CloudResult& cloud) {
  const std::vector<ir::NodeId> fields = contour_fields(scene);
  const runtime::PointList& points = cloud.cloud.points;
  std::vector<render::ContourLines> all;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const Contour& c = scene.contours[k];
    const auto g = codegen::make_evaluator(state_->graph, fields[k], {.gradient = false, .interval = false, .mean_value = false}, run.backend);
    render::ContourLines lines{c.field.text, c.space, c.levels, c.width, c.color, {}, {}, {}, {}};
    lines.field = [g](std::size_t n, const double* x, const double* y, const double* z, double* out) { g->batch(n, x, y, z, out); };
    if (c.levels.empty()) {
      std::vector<float> values = evaluate_at_points(state_->graph, fields[k], points, run.backend, state_->threads);
      for (std::size_t i = 0; i < points.size(); ++i) {
        if (points[i].kind != runtime::ObjectKind::Surface) values[i] = std::numeric_limits<float>::quiet_NaN();
      }
      lines.levels = contour_levels(c, values, is_curvature(c.field));
    }
    if (c.space == render::ContourSpace::Object)
      lines.nodes = node_fields(points, {cloud.box, functions(load(scene.surfaces.front()).plotted, run.test, run.backend).batch, lines.field, state_->threads});
    all.push_back(std::move(lines));
  }
  return all;
}

runtime::PointList Session::contour_points(const Scene& scene, const Run& run) {
  contour_fields(scene);
  const CloudResult cloud = this->cloud(scene, run);
  const Drawn& d = drawn(scene, run, cloud);
  const runtime::PointBatch& f = functions(load(scene.surfaces.front()).plotted, run.test, run.backend).batch;
  runtime::PointList points;
  for (std::size_t k = 0; k < d.contours.size(); ++k) {
    const runtime::PointList part =
        scene::contour_points(cloud.cloud.points, {cloud.box, f, d.contours[k].field, state_->threads}, d.contours[k].levels, static_cast<std::uint8_t>(k));
    points.insert(points.end(), part.begin(), part.end());
  }
  return points;
}

std::vector<std::vector<double>> Session::drawn_levels(const Scene& scene, const Run& run) {
  contour_fields(scene);
  std::vector<std::vector<double>> levels;
  for (const render::ContourLines& lines : drawn(scene, run, cloud(scene, run)).contours) levels.push_back(lines.levels);
  return levels;
}

render::RenderOptions Session::render_options(const Scene& scene, const View& view, const Drawn& drawn) {
  render::RenderOptions options;
  options.view = camera_of(view, load(scene.surfaces.front()).surface.view);
  options.shading = shading_of(view);
  options.antialias = view.antialias;
  options.splat_scale = view.splat;
  options.threads = state_->threads;
  options.contours = drawn.contours;
  if (scene.color_by) options.legend = render::Legend{drawn.field_range, scene.color_by->text};
  return options;
}

ImageResult Session::image(const Scene& scene, const Run& run, const View& view) {
  const LoadedSurface& surface = load(scene.surfaces.front());
  if (scene.explode && !scene.clip) throw std::invalid_argument("an exploded view needs a clip to explode along");
  contour_fields(scene);
  // The fields' formulas are parsed before the long part, so that a bad one fails at once.
  if (scene.color_by) field_expression(state_->graph, state_->library, surface.root, *scene.color_by);
  if (scene.clip) field_expression(state_->graph, state_->library, surface.root, *scene.clip);
  if (view.renderer == Renderer::Raycast) return ray_cast_image(scene, run, view);
  const CloudResult cloud = this->cloud(scene, run);
  std::optional<State::KeptImage>& kept = state_->image;
  if (kept && cloud.reused && kept->scene == scene && kept->run == run && kept->view == view)
    return {kept->image, cloud.cloud, true, 0, kept->field_range, {}};

  const auto start = std::chrono::steady_clock::now();
  const Drawn& d = drawn(scene, run, cloud);
  render::Drawing drawing = render::drawing_of(d.points.empty() ? cloud.cloud.points : d.points, cloud.box);
  drawing.marks = d.marks;
  drawing.field = d.field;
  drawing.field_range = d.field_range;
  render::Image image = render::render(drawing, render_options(scene, view, d));
  kept.reset();
  kept.emplace(State::KeptImage{scene, run, view, std::move(image), d.field_range, {}});
  return {kept->image, cloud.cloud, cloud.reused, seconds_since(start), d.field_range, {}};
}

}  // namespace isocloud::scene
