#include "scene_options.h"

#include <charconv>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "isocloud/parser/parser.h"
#include "isocloud/parser/surface_file.h"
#include "isocloud/render/renderer.h"

namespace isocloud::cli {

namespace {

template <class Enum>
using Names = std::map<std::string, Enum>;

const Names<runtime::ExclusionTest> tests = {
    {"interval", runtime::ExclusionTest::Interval}, {"affine", runtime::ExclusionTest::Affine}, {"mvf", runtime::ExclusionTest::MeanValue}};
const Names<runtime::RenderPoint> render_points = {{"center", runtime::RenderPoint::Center}, {"centroid", runtime::RenderPoint::Centroid}};
const Names<runtime::Closeness> closenesses = {{"value", runtime::Closeness::Value}, {"distance", runtime::Closeness::Distance}};
const Names<scene::Renderer> renderers = {{"points", scene::Renderer::Points}, {"raycast", scene::Renderer::Raycast}};
const Names<codegen::Backend> backends = {
    {"jit", codegen::Backend::Jit}, {"interpreter", codegen::Backend::Interpreter}, {"emitted-c", codegen::Backend::EmittedC}};

template <class Enum>
std::string name_of(const Names<Enum>& names, Enum value) {
  for (const auto& [name, v] : names) {
    if (v == value) return name;
  }
  return "?";
}

// An option naming one of `names`; its help shows the names and the default.
template <class Enum>
void add_choice(CLI::App& command, const std::string& flag, Enum& value, const Names<Enum>& names, const std::string& help) {
  std::string choices;
  for (const auto& entry : names) choices += (choices.empty() ? "" : "|") + entry.first;
  command.add_option(flag, value, help + " (default " + name_of(names, value) + ")")
      ->transform(CLI::CheckedTransformer(names).description(""))
      ->type_name(choices);
}

// A whole number, all of `text`; nothing where it is not one or is too large.
std::optional<int> whole_number(std::string_view text) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

void parse_size(const std::string& text, scene::View& view) {
  const std::size_t x = text.find('x');
  const std::optional<int> w = whole_number(std::string_view(text).substr(0, x));
  const std::optional<int> h = x == std::string::npos ? w : whole_number(std::string_view(text).substr(x + 1));
  if (!w || !h) throw std::runtime_error("--size '" + text + "': expected W or WxH, such as 1200 or 800x600");
  const auto fits = [](int side) { return side >= render::min_image_side && side <= render::max_image_side; };
  if (!fits(*w) || !fits(*h))
    throw std::runtime_error("--size '" + text + "': each side must be from " + std::to_string(render::min_image_side) +
                             " to " + std::to_string(render::max_image_side) + " pixels");
  render::check_picture_memory(*w, *h);
  view.width = *w;
  view.height = *h;
}

std::array<double, 2> parse_direction(const std::string& text) {
  const parser::SourcePtr source = parser::make_source("--view", text);
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos) throw parser::FormulaError(source, {0, text.size()}, "expected AZ,EL in degrees");
  return {parser::parse_constant(source, 0, comma, {}), parser::parse_constant(source, comma + 1, text.size(), {})};
}

runtime::Box parse_box(const std::string& option, const std::string& text) {
  const parser::Box box = parser::parse_box(parser::make_source(option, text), {0, text.size()});
  return runtime::Box{box.lo, box.hi};
}

runtime::HalfSpace parse_half_space(const std::string& text) {
  const parser::SourcePtr source = parser::make_source("--half-space", text);
  std::array<double, 4> v{};
  std::size_t start = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t comma = k < 3 ? text.find(',', start) : text.size();
    if (comma == std::string::npos) throw parser::FormulaError(source, {0, text.size()}, "expected NX,NY,NZ,OFFSET");
    v[k] = parser::parse_constant(source, start, comma, {});
    start = comma + 1;
  }
  return {{v[0], v[1], v[2]}, v[3]};
}

render::Rgb parse_color(const std::string& text) {
  try {
    return render::parse_color(text);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
}

// An option parsed into `target` as CLI11 reads it.
template <class T, class Parse>
CLI::Option* add_parsed(CLI::App& command, const std::string& flag, T& target, Parse parse, const std::string& help) {
  return command.add_option_function<std::string>(flag, [&target, parse](const std::string& text) { target = parse(text); }, help);
}

}  // namespace
// The latest --contour, which `option` applies to.
scene::Contour& latest_contour(scene::Scene& scene, const std::string& option) {
  if (scene.contours.empty()) throw std::runtime_error(option + ": give --contour FIELD first; it applies to the latest --contour");
  return scene.contours.back();
}

// A constant expression that must be a positive number, for `option`.
double positive_constant(const std::string& option, const std::string& text) {
  const double v = parser::parse_constant(parser::make_source(option, text), 0, text.size(), parser::Environment{});
  if (!(v > 0) || !std::isfinite(v)) throw std::runtime_error(option + " '" + text + "': must be a positive number");
  return v;
}

// "c1,c2,..." with each level a constant expression.
std::vector<double> parse_levels(const std::string& text) {
  const parser::SourcePtr source = parser::make_source("--levels", text);
  std::vector<double> levels;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    levels.push_back(parser::parse_constant(source, start, comma, parser::Environment{}));
    start = comma + 1;
  }
  return levels;
}

// An option that sets something of the latest contour, in command-line order.
template <class Parse>
CLI::Option* add_contour_setting(CLI::App& command, const std::string& flag, scene::Scene& scene, Parse set, const std::string& help) {
  return command
      .add_option_function<std::string>(flag, [&scene, flag, set](const std::string& text) { set(latest_contour(scene, flag), text); }, help)
      ->trigger_on_parse();
}

const Names<render::ContourSpace> contour_spaces = {{"image", render::ContourSpace::Image}, {"object", render::ContourSpace::Object}};

std::string levels_text(const std::vector<double>& levels) {
  std::ostringstream out;
  for (std::size_t k = 0; k < levels.size(); ++k) out << (k == 0 ? "" : ",") << levels[k];
  return out.str();
}

std::string box_text(const runtime::Box& b) {
  std::ostringstream out;
  out << b.lo[0] << ',' << b.hi[0] << ',' << b.lo[1] << ',' << b.hi[1] << ',' << b.lo[2] << ',' << b.hi[2];
  return out.str();
}

void add_surface_options(CLI::App& command, scene::SurfaceSource& surface) {
  command.add_option("formula", surface.formula.text, "a formula such as \"x^2 + y^2 + z^2 - 1\", a surface name, or a .surf file")
      ->required();
  command.add_option("-D,--define", surface.defines, "give a parameter a value (a constant expression)")->type_name("NAME=VALUE");
}

void add_box_option(CLI::App& command, scene::Scene& scene) {
  add_parsed(command, "--box", scene.box, [](const std::string& t) { return parse_box("--box", t); },
             "the box: x0,x1 (a cube) or x0,x1,y0,y1,z0,z1; default the surface's")
      ->type_name("BOX");
}

void add_region_option(CLI::App& command, scene::Run& run) {
  add_parsed(command, "--region", run.region, [](const std::string& t) { return parse_box("--region", t); },
             "compute only the nodes meeting this box, on the lattice of the whole box (the same points there)")
      ->type_name("BOX");
  command
      .add_option_function<std::vector<std::string>>(
          "--half-space",
          [&run](const std::vector<std::string>& texts) {
            for (const std::string& t : texts) run.half_spaces.push_back(parse_half_space(t));
          },
          "compute only the nodes meeting the half-space NX x + NY y + NZ z + OFFSET >= 0 (repeatable: a view's frustum)")
      ->type_name("NX,NY,NZ,OFFSET");
}

void add_color_by_option(CLI::App& command, scene::Scene& scene) {
  add_parsed(command, "--color-by", scene.color_by, [](const std::string& t) { return scene::Expression{"--color-by", t}; },
             "colour by gauss, mean or any formula, on a diverging map")
      ->type_name("FIELD");
}

void add_curve_options(CLI::App& command, scene::Scene& scene) {
  command
      .add_option_function<std::vector<std::string>>(
          "--intersect",
          [&scene](const std::vector<std::string>& formulas) {
            for (const std::string& text : formulas) {
              scene.surfaces.push_back({{"--intersect", text}, {}});
              scene.curves.emplace_back(0, static_cast<int>(scene.surfaces.size() - 1));
            }
          },
          "also draw the curve where this surface (a formula, name or .surf file) meets the first; repeatable")
      ->type_name("SURFACE");
  command.add_flag_function("--show", [&scene](std::int64_t on) { scene.shown = on > 0 ? scene::all_surfaces : 1; },
                            "also draw the --intersect surfaces, in the --show-front and --show-back colours");
}

void add_drawing_options(CLI::App& command, scene::Scene& scene) {
  const auto expression = [](std::string origin) {
    return [origin](const std::string& text) { return scene::Expression{origin, text}; };
  };
  add_color_by_option(command, scene);
  add_parsed(command, "--color-range", scene.color_range,
             [](const std::string& t) {
               return positive_constant("--color-range", t);
             },
             "the --color-by value drawn fully saturated (default: the 98th percentile of its size on the cloud)")
      ->type_name("VALUE");
  add_parsed(command, "--clip", scene.clip, expression("--clip"), "keep only where this formula is <= 0 (e.g. \"x+y+z\")")
      ->type_name("FORMULA");
  add_parsed(command, "--clip-box", scene.clip_box, [](const std::string& t) { return parse_box("--clip-box", t); },
             "keep only the points in this box")
      ->type_name("BOX");
  command.add_option("--explode", scene.explode, "with --clip, draw the clipped-away side too, moved this far along the clip's normal")
      ->type_name("DISTANCE");
}

void add_contour_options(CLI::App& command, scene::Scene& scene) {
  command
      .add_option_function<std::string>(
          "--contour", [&scene](const std::string& text) {
            scene::Contour c;
            c.field.text = text;
            scene.contours.push_back(c);
          },
          "draw contour lines of gauss, mean, a formula or a surface on the surface (repeatable)")
      ->trigger_on_parse()
      ->type_name("FIELD");
  add_contour_setting(command, "--levels", scene, [](scene::Contour& c, const std::string& t) { c.levels = parse_levels(t); },
                      "the contour's levels (default ten spread over the field's range)")
      ->type_name("C1,C2,...");
  add_contour_setting(command, "--every", scene, [](scene::Contour& c, const std::string& t) {
    c.every = positive_constant("--every", t);
  }, "a level at every multiple of D in the field's range")->type_name("D");
  add_contour_setting(command, "--contour-space", scene, [](scene::Contour& c, const std::string& t) {
    if (!contour_spaces.contains(t)) throw std::runtime_error("--contour-space '" + t + "': expected image or object");
    c.space = contour_spaces.at(t);
  }, "image: g at each pixel (default); object: over each node's polygon")->type_name("image|object");
  add_contour_setting(command, "--contour-width", scene, [](scene::Contour& c, const std::string& t) {
    const double w = parser::parse_constant(parser::make_source("--contour-width", t), 0, t.size(), parser::Environment{});
    if (!(w >= 0.25 && w <= 64)) throw std::runtime_error("--contour-width '" + t + "': expected pixels from 0.25 to 64");
    c.width = w;
  }, "the lines' width in pixels (default 1.5)")->type_name("PX");
  add_contour_setting(command, "--contour-color", scene, [](scene::Contour& c, const std::string& t) { c.color = parse_color(t); },
                      "the lines' colour (default black)")->type_name("COLOR");
}

void add_backend_option(CLI::App& command, codegen::Backend& backend) {
  add_choice(command, "--backend", backend, backends, "what compiles the evaluators");
}

void add_run_options(CLI::App& command, scene::Run& run, int& threads) {
  command.add_option("--depth", run.depth, "plot depth: 2^depth cells along each side of the box")
      ->check(CLI::Range(runtime::min_plot_depth, runtime::max_plot_depth));
  add_choice(command, "--test", run.test, tests, "exclusion test");
  command.add_flag_function("--no-prune", [&run](std::int64_t) { run.prune = false; }, "keep every node the exclusion test cannot exclude");
  add_choice(command, "--render-point", run.render_point, render_points, "render point: node center or polygon centroid");
  add_choice(command, "--closeness", run.closeness, closenesses, "pruning's measure of closeness: |f| (value) or |f|/|grad f| (distance)");
  command.add_option("--max-points", run.max_points, "stop with a partial cloud beyond this many points")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, runtime::max_point_budget));
  add_backend_option(command, run.backend);
  command.add_option("--threads", threads, "threads (default: all cores)")->check(CLI::Range(1, 1024));
}

void add_view_options(CLI::App& command, scene::View& view) {
  command.add_option_function<std::string>("--size", [&view](const std::string& t) { parse_size(t, view); },
                                           "image size in pixels: W or WxH (default 1200)")
      ->type_name("W[xH]");
  CLI::Option* view_direction =
      add_parsed(command, "--view", view.direction, parse_direction, "azimuth and elevation in degrees (default: the surface's)")
          ->type_name("AZ,EL");
  CLI::Option* look_from =
      add_parsed(command, "--look-from", view.look_from, [](const std::string& t) { return parse_point(t, "--look-from"); },
                 "the eye's position, instead of --view")
          ->type_name("X,Y,Z");
  CLI::Option* look_at =
      add_parsed(command, "--look-at", view.look_at, [](const std::string& t) { return parse_point(t, "--look-at"); },
                 "the point looked at, instead of the framed centre; the view is not fitted: --fov spans the image's height")
          ->type_name("X,Y,Z");
  command.add_flag("--orthographic", view.orthographic, "orthographic instead of perspective projection");
  command.add_option("--fov", view.fov, "field of view in degrees: sets the eye's distance (perspective)")->check(CLI::Range(1.0, 150.0));
  CLI::Option* distance =
      add_parsed(command, "--distance", view.distance, [](const std::string& t) { return positive_constant("--distance", t); },
                 "the eye's distance from the framed centre, instead of --fov")
          ->type_name("D");
  CLI::Option* framing =
      add_parsed(command, "--frame", view.framing, render::parse_framing, "what fills the picture: the drawn points, or the whole box")
          ->type_name("points|box");
  // Options that say the same thing two ways are refused together, rather than one silently winning.
  view_direction->excludes(look_from);
  distance->excludes(look_from);
  look_at->excludes(framing);
  command.add_option("--aa", view.antialias, "jittered passes averaged (antialiasing)")->check(CLI::Range(1, render::max_antialias));
  add_parsed(command, "--front", view.front, parse_color, "colour where the normal faces the viewer");
  add_parsed(command, "--back", view.back, parse_color, "colour where it faces away");
  add_parsed(command, "--singular", view.singular, parse_color, "colour of singular points (drawn unlit)");
  add_parsed(command, "--background", view.background, parse_color, "background colour");
  add_parsed(command, "--curve-color", view.curve, parse_color, "colour of the --intersect curves (drawn unlit)");
  add_parsed(command, "--show-front", view.show_front, parse_color, "front colour of the --show surfaces");
  add_parsed(command, "--show-back", view.show_back, parse_color, "back colour of the --show surfaces");
  command.add_option("--splat", view.splat, "splat size over the projected node diagonal")->check(CLI::Range(0.25, 8.0));
  add_choice(command, "--renderer", view.renderer, renderers, "the cloud's points splatted, or interval ray casting");
  add_parsed(command, "--eps", view.eps, [](const std::string& t) { return positive_constant("--eps", t); },
             "ray casting: the width along the ray to which roots are isolated (default 1e-9)")
      ->type_name("E");
}

std::array<double, 3> parse_point(const std::string& text, const std::string& option) {
  const parser::SourcePtr source = parser::make_source(option, text);
  std::array<double, 3> point{};
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = i < 2 ? text.find(',', start) : text.size();
    if (comma == std::string::npos) throw parser::FormulaError(source, {start, text.size()}, "expected three coordinates X,Y,Z");
    point[static_cast<std::size_t>(i)] = parser::parse_constant(source, start, comma, parser::Environment{});
    start = comma + 1;
  }
  return point;
}

void check_scene(const scene::Scene& scene) {
  if (scene.explode && !scene.clip) throw std::runtime_error("--explode needs --clip: it moves the side the clip hides");
}

std::string describe(const scene::Scene& s, const scene::Run& r, const scene::View& v) {
  std::ostringstream out;
  const scene::SurfaceSource& surface = s.surfaces.front();
  out << "surface " << surface.formula.text << "\n";
  for (const std::string& d : surface.defines) out << "param " << d << "\n";
  out << "depth " << r.depth << ", test " << name_of(tests, r.test) << (r.prune ? "" : ", no pruning") << ", backend "
      << name_of(backends, r.backend) << ", box " << (s.box ? box_text(*s.box) : "(the surface's)") << "\n";
  out << "size " << v.width << "x" << v.height << ", view ";
  if (v.direction) {
    out << (*v.direction)[0] << "," << (*v.direction)[1];
  } else {
    out << "(the surface's)";
  }
  if (v.look_from) out << ", look-from " << (*v.look_from)[0] << "," << (*v.look_from)[1] << "," << (*v.look_from)[2];
  if (v.distance > 0) out << ", distance " << v.distance;
  out << ", frame " << (v.framing == render::Framing::Points ? "points" : "box") << ", aa " << v.antialias << ", renderer "
      << name_of(renderers, v.renderer);
  if (v.renderer == scene::Renderer::Raycast) out << ", eps " << v.eps;
  if (s.color_by) out << ", color-by " << s.color_by->text;
  if (s.color_range) out << ", color-range " << *s.color_range;
  if (s.clip) out << ", clip " << s.clip->text;
  if (s.clip_box) out << ", clip-box " << box_text(*s.clip_box);
  if (s.explode) out << ", explode " << *s.explode;
  out << "\n";
  for (std::size_t i = 1; i < s.surfaces.size(); ++i) out << "intersect " << s.surfaces[i].formula.text << "\n";
  if (s.surfaces.size() > 1) out << "show " << (s.shown > 1 ? "on" : "off") << "\n";
  for (const scene::Contour& c : s.contours) {
    out << "contour " << c.field.text;
    if (!c.levels.empty()) out << ", levels " << levels_text(c.levels);
    if (c.every) out << ", every " << *c.every;
    out << ", contour-space " << name_of(contour_spaces, c.space) << ", contour-width " << c.width << ", contour-color "
        << c.color.r << "," << c.color.g << "," << c.color.b << "\n";
  }
  return out.str();
}

void add_image_request_options(CLI::App& command, ImageRequest& request) {
  add_surface_options(command, request.scene.surfaces.front());
  add_curve_options(command, request.scene);
  add_box_option(command, request.scene);
  add_run_options(command, request.run, request.threads);
  add_drawing_options(command, request.scene);
  add_contour_options(command, request.scene);
  add_view_options(command, request.view);
}

}  // namespace isocloud::cli
