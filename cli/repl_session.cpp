#include "repl_session.h"

#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include "command_support.h"
#include "commands.h"
#include "derivatives.h"
#include "interruptible.h"
#include "intersection_check.h"
#include "isocloud/ir/derivative.h"
#include "isocloud/ir/interpreter.h"
#include "isocloud/ir/printer.h"
#include "isocloud/render/image.h"
#include "isocloud/runtime/ply_writer.h"
#include "scene_options.h"

namespace isocloud::cli {

namespace {

constexpr const char* help_text = R"(Commands:
  surface NAME|FORMULA|FILE   the surface to explore (also: formula)
  param NAME=VALUE            give a parameter a value; 'param clear' forgets them all
  set OPTION VALUE            any option of 'isocloud render': depth, box, test, no-prune,
                              render-point, closeness, max-points, backend, threads, size, view,
                              look-from, orthographic, fov, distance, frame, aa, color-by,
                              color-range, clip, clip-box, explode, intersect, show, front,
                              back, singular, curve-color, show-front, show-back, background,
                              splat, contour (adds one), levels, every, contour-space,
                              contour-width, contour-color (of the latest contour)
                              ('none' switches off box, color-by, color-range, clip, clip-box,
                              explode, look-from and distance, and forgets every intersect and
                              contour; each 'set intersect SURFACE' adds one; 'set show on|off')
  view AZ,EL                  the same as 'set view AZ,EL'
  render FILE                 render to an image (the cloud is reused when only the view,
                              colours or clipping changed)
  points FILE                 write the point cloud as PLY
  stats                       statistics of the last point cloud
  eval X,Y,Z                  f and its gradient at a point
  diff WRT [X,Y,Z]            x, y, z, grad, hessian, gauss or mean: formulas, or values at a point
  list                        the named surfaces
  show                        the current settings
  help                        this text
  quit                        end the session (also: exit, Ctrl-D)
Ctrl-C stops a running subdivision and keeps the session.
)";

std::vector<std::string> split(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// The text after the command word, as typed (formulas contain spaces).
std::string rest_of(const std::string& line) {
  const std::size_t start = line.find_first_not_of(" \t");
  const std::size_t gap = line.find_first_of(" \t", start);
  if (gap == std::string::npos) return "";
  const std::size_t from = line.find_first_not_of(" \t", gap);
  const std::size_t to = line.find_last_not_of(" \t");
  return from == std::string::npos ? "" : line.substr(from, to - from + 1);
}

}  // namespace

ReplSession::ReplSession(std::ostream& out)
    : out_(out), session_(standard_library()), scene_(scene::scene_of({{"formula", "sphere"}, {}})) {}

bool ReplSession::execute(const std::string& line) {
  const std::vector<std::string> words = split(line);
  if (words.empty() || words[0][0] == '#') return true;
  const std::string& command = words[0];
  const std::string argument = rest_of(line);
  const auto need = [&](const char* what) {
    if (argument.empty()) throw std::runtime_error(command + ": expected " + what + " (see 'help')");
  };
  if (command == "quit" || command == "exit") return false;
  if (command == "help") {
    out_ << help_text;
  } else if (command == "surface" || command == "formula") {
    need("a surface name, formula or file");
    set_surface(argument);
  } else if (command == "param") {
    need("NAME=VALUE or 'clear'");
    set_parameter(argument);
  } else if (command == "set") {
    set_option(words);
  } else if (command == "view") {
    need("AZ,EL");
    set_option({"set", "view", argument});
  } else if (command == "render") {
    need("an image file");
    render(argument);
  } else if (command == "points") {
    need("a PLY file");
    write_points(argument);
  } else if (command == "stats") {
    print_stats();
  } else if (command == "eval") {
    need("X,Y,Z");
    evaluate(argument);
  } else if (command == "diff") {
    differentiate(words);
  } else if (command == "list") {
    list_surfaces(out_, false);
  } else if (command == "show") {
    out_ << describe(scene_, run_, view_);
  } else {
    throw std::runtime_error("unknown command '" + command + "' (see 'help')");
  }
  return true;
}

void ReplSession::set_surface(const std::string& formula) {
  scene::SurfaceSource next = scene_.surfaces.front();
  next.formula.text = formula;
  const scene::LoadedSurface& loaded = session_.load(next);  // throws before anything changes
  scene_.surfaces.front() = next;
  out_ << "surface: " << (loaded.surface.title.empty() ? formula : loaded.surface.title) << "\n";
}

void ReplSession::set_parameter(const std::string& assignment) {
  scene::SurfaceSource next = scene_.surfaces.front();
  if (assignment == "clear") {
    next.defines.clear();
  } else {
    next.defines.push_back(assignment);
  }
  session_.load(next);
  scene_.surfaces.front() = next;
}

// `set NAME VALUE` is `--NAME=VALUE` to the options of `isocloud render`, so
// that every check of the command applies; a refused value changes nothing.
void ReplSession::set_option(const std::vector<std::string>& words) {
  if (words.size() < 3) throw std::runtime_error("set: expected an option and a value, such as 'set depth 8' (see 'help')");
  std::string value = words[2];
  for (std::size_t i = 3; i < words.size(); ++i) value += " " + words[i];
  scene::Scene scene = scene_;
  scene::Run run = run_;
  scene::View view = view_;
  int threads = threads_;  // 0: all cores
  // Settings that 'none' switches off, which no command-line value can say.
  const std::map<std::string, std::function<void()>> clearable = {
      {"box", [&] { scene.box.reset(); }},           {"color-by", [&] { scene.color_by.reset(); }},
      {"color-range", [&] { scene.color_range.reset(); }},
      {"clip", [&] { scene.clip.reset(); }},         {"clip-box", [&] { scene.clip_box.reset(); }},
      {"look-from", [&] { view.look_from.reset(); }}, {"distance", [&] { view.distance = 0; }},
      {"explode", [&] { scene.explode.reset(); }},
      {"intersect", [&] {
         scene.surfaces.resize(1);
         scene.curves.clear();
       }},
      {"contour", [&] { scene.contours.clear(); }}};
  if (value == "none" && clearable.contains(words[1])) {
    clearable.at(words[1])();
  } else {
    CLI::App parser;
    add_box_option(parser, scene);
    add_run_options(parser, run, threads);
    add_drawing_options(parser, scene);
    add_curve_options(parser, scene);
    add_contour_options(parser, scene);
    add_view_options(parser, view);
    try {
      parser.parse(std::vector<std::string>{"--" + words[1] + "=" + value});
    } catch (const CLI::ParseError& e) {
      throw std::runtime_error("set " + words[1] + ": " + e.what());
    }
  }
  if (threads != threads_) session_.set_threads(threads);
  scene_ = std::move(scene);
  run_ = run;
  view_ = view;
  threads_ = threads;
}

const scene::LoadedSurface& ReplSession::surface() { return session_.load(scene_.surfaces.front()); }

void ReplSession::render(const std::string& output) {
  check_scene(scene_);
  const scene::ImageResult result =
      interruptible(session_, "the session goes on", [&](scene::Session& s) { return s.image(scene_, run_, view_); });
  if (!result.rays) check_intersections(session_, scene_, run_, *session_.kept_cloud(), out_);
  render::write_image(result.image, output);
  out_ << output << ": ";
  if (result.rays) {
    out_ << ray_stats_text(*result.rays) << ", ray cast in " << format_seconds(result.seconds) << "\n";
    return;
  }
  out_ << result.cloud.points.size() << " points ("
       << (result.cloud_reused ? "reused the point cloud" : "engine " + format_seconds(result.cloud.stats.seconds))
       << "), render " << format_seconds(result.seconds) << "\n";
}

void ReplSession::write_points(const std::string& output) {
  const scene::CloudResult result =
      interruptible(session_, "the session goes on", [&](scene::Session& s) { return s.cloud(scene_, run_); });
  check_intersections(session_, scene_, run_, result, out_);
  runtime::write_ply(result.cloud.points, output, false);
  out_ << output << ": " << result.cloud.points.size() << " points\n";
}

void ReplSession::print_stats() {
  const std::optional<scene::CloudResult> kept = session_.kept_cloud();
  if (!kept) throw std::runtime_error("stats: no point cloud yet (try 'render FILE')");
  const runtime::EngineStats& s = kept->cloud.stats;
  out_ << kept->cloud.points.size() << " points in " << format_seconds(s.seconds) << "; " << s.plotting_nodes
       << " plotting nodes, " << s.pruned << " pruned, " << s.proven << " quandaries proven, " << s.refuted << " refuted, "
       << s.shared << " shared"
       << (s.stopped == runtime::StopReason::Finished ? "" : "; stopped: " + stop_reason_text(s.stopped)) << "\n";
  for (std::size_t d = 0; d < s.depths.size(); ++d)
    out_ << "  depth " << d << ": " << s.depths[d].nodes << " nodes, " << s.depths[d].interval_evaluations
         << " exclusion tests, " << s.depths[d].excluded_by_parent << " excluded by their parent's form, "
         << s.depths[d].point_evaluations << " point evaluations\n";
}

void ReplSession::evaluate(const std::string& text) {
  const scene::LoadedSurface& f = surface();
  ir::Graph& graph = session_.graph();
  const std::array<double, 3> p = parse_point(text, "eval");
  const ir::Gradient g = ir::gradient(graph, f.root);
  out_ << "f = " << format_value(ir::evaluate(graph, f.root, p[0], p[1], p[2])) << ", grad = "
       << format_value(ir::evaluate(graph, g[0], p[0], p[1], p[2])) << ", "
       << format_value(ir::evaluate(graph, g[1], p[0], p[1], p[2])) << ", "
       << format_value(ir::evaluate(graph, g[2], p[0], p[1], p[2])) << "\n";
}

void ReplSession::differentiate(const std::vector<std::string>& words) {
  if (words.size() < 2 || words.size() > 3) throw std::runtime_error("diff: expected WRT [X,Y,Z] (see 'help')");
  const scene::LoadedSurface& f = surface();
  ir::Graph& graph = session_.graph();
  ir::Differentiator d(graph);
  for (const DerivativeComponent& c : derivative_components(d, f.root, words[1])) {
    if (words.size() == 3) {
      const std::array<double, 3> p = parse_point(words[2], "diff");
      out_ << format_value(ir::evaluate(graph, c.node, p[0], p[1], p[2]));
    } else {
      out_ << ir::to_formula(graph, c.node, " ");
    }
    out_ << (c.label.empty() ? "" : "  # " + c.label) << "\n";
  }
}

}  // namespace isocloud::cli
