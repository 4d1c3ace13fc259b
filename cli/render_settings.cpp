#include "render_settings.h"

#include <charconv>
#include <chrono>
#include <optional>
#include <string_view>
#include <cmath>
#include <stdexcept>

#include "engine_options.h"
#include "isocloud/ir/curvature.h"
#include "isocloud/parser/parser.h"
#include "isocloud/render/point_fields.h"

namespace isocloud::cli {

void RenderSettings::add_to(CLI::App& command) {
  command.add_option("--size", size, "image size in pixels: W or WxH (default 1200)")->type_name("W[xH]");
  command.add_option("--view", view, "azimuth and elevation in degrees (default: the surface's)")->type_name("AZ,EL");
  command.add_option("--look-from", look_from, "the eye's position, instead of --view")->type_name("X,Y,Z");
  command.add_flag("--orthographic", orthographic, "orthographic instead of perspective projection");
  command.add_option("--fov", fov, "field of view in degrees: sets the eye's distance (perspective)")->check(CLI::Range(1.0, 150.0));
  command.add_option("--distance", distance, "the eye's distance from the box centre, instead of --fov")->check(CLI::PositiveNumber);
  command.add_option("--aa", aa, "jittered passes averaged (antialiasing)")->check(CLI::Range(1, render::max_antialias));
  command.add_option("--color-by", color_by, "colour by gauss, mean or any formula, on a diverging map")->type_name("FIELD");
  command.add_option("--clip", clip, "keep only where this formula is <= 0 (e.g. \"x+y+z\")")->type_name("FORMULA");
  command.add_option("--clip-box", clip_box, "keep only the points in this box")->type_name("BOX");
  command.add_option("--front", front, "colour where the normal faces the viewer");
  command.add_option("--back", back, "colour where it faces away");
  command.add_option("--singular", singular, "colour of singular points (drawn unlit)");
  command.add_option("--background", background, "background colour");
  command.add_option("--splat", splat, "splat size over the projected node diagonal")->check(CLI::Range(0.25, 8.0));
}

namespace {

// A whole number, all of `text`; nothing where it is not one or is too large.
std::optional<int> whole_number(std::string_view text) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

void parse_size(const std::string& text, render::ViewOptions& view) {
  const std::size_t x = text.find('x');
  const std::optional<int> w = whole_number(std::string_view(text).substr(0, x));
  const std::optional<int> h = x == std::string::npos ? w : whole_number(std::string_view(text).substr(x + 1));
  if (!w || !h) throw std::runtime_error("--size '" + text + "': expected W or WxH, such as 1200 or 800x600");
  if (*w < render::min_image_side || *h < render::min_image_side || *w > render::max_image_side || *h > render::max_image_side)
    throw std::runtime_error("--size '" + text + "': each side must be from " + std::to_string(render::min_image_side) +
                             " to " + std::to_string(render::max_image_side) + " pixels");
  view.width = *w;
  view.height = *h;
}

render::ViewOptions view_options(const RenderSettings& s, const parser::View& surface_view) {
  render::ViewOptions view;
  parse_size(s.size, view);
  view.azimuth = surface_view.azimuth;
  view.elevation = surface_view.elevation;
  if (!s.view.empty()) {
    const parser::SourcePtr source = parser::make_source("--view", s.view);
    const std::size_t comma = s.view.find(',');
    if (comma == std::string::npos) throw parser::FormulaError(source, {0, s.view.size()}, "expected AZ,EL in degrees");
    view.azimuth = parser::parse_constant(source, 0, comma, {});
    view.elevation = parser::parse_constant(source, comma + 1, s.view.size(), {});
  }
  if (!s.look_from.empty()) view.look_from = parse_point(s.look_from, "--look-from");
  view.orthographic = s.orthographic;
  view.fov = s.fov;
  view.distance = s.distance;
  return view;
}

render::Shading shading(const RenderSettings& s) {
  render::Shading shading;
  shading.front = render::parse_color(s.front);
  shading.back = render::parse_color(s.back);
  shading.singular = render::parse_color(s.singular);
  shading.background = render::parse_color(s.background);
  return shading;
}

// gauss, mean, or a formula in x, y and z.
ir::NodeId color_field(LoadedFormula& surface, const std::string& field) {
  ir::Differentiator d(surface.graph);
  if (field == "gauss") return ir::gaussian_curvature(d, surface.root);
  if (field == "mean") return ir::mean_curvature(d, surface.root);
  return parser::parse_formula(surface.graph, parser::make_source("--color-by", field));
}

render::Clipping clipping(LoadedFormula& surface, const RenderSettings& s) {
  render::Clipping c;
  if (!s.clip.empty()) c.surface = parser::parse_formula(surface.graph, parser::make_source("--clip", s.clip));
  if (!s.clip_box.empty()) {
    const runtime::Box b = engine_box(s.clip_box, {});
    c.box = std::array<double, 6>{b.lo[0], b.hi[0], b.lo[1], b.hi[1], b.lo[2], b.hi[2]};
  }
  return c;
}

}  // namespace

void RenderSettings::check() const {
  view_options(*this, {});
  try {
    shading(*this);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
}

RenderSummary render_to_file(LoadedFormula& surface, const runtime::PointCloud& cloud,
                             const runtime::EngineOptions& engine, const RenderSettings& settings,
                             const std::string& output, int threads) {
  const auto start = std::chrono::steady_clock::now();
  render::RenderOptions options;
  options.view = view_options(settings, surface.surface.view);
  options.shading = shading(settings);
  options.antialias = settings.aa;
  options.splat_scale = settings.splat;
  options.threads = threads;
  render::Drawing drawing = render::drawing_of(cloud, engine.box);
  const render::Clipping clip = clipping(surface, settings);
  const double plot_node = std::ldexp(drawing.box_side, -engine.depth);
  if (clip.surface || clip.box) drawing.marks = render::clip_marks(surface.graph, clip, cloud.points, plot_node, threads);
  RenderSummary summary;
  if (!settings.color_by.empty()) {
    drawing.field = render::evaluate_at_points(surface.graph, color_field(surface, settings.color_by), cloud.points, threads);
    drawing.field_range = summary.field_range = render::symmetric_range(drawing.field);
    options.legend = render::Legend{drawing.field_range, settings.color_by};
  }
  render::write_image(render::render(drawing, options), output);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace isocloud::cli
