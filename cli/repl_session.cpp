#include "repl_session.h"

#include <map>
#include <sstream>
#include <stdexcept>

#include "commands.h"
#include "derivatives.h"
#include "isocloud/ir/derivative.h"
#include "isocloud/ir/interpreter.h"
#include "isocloud/ir/printer.h"
#include "isocloud/runtime/ply_writer.h"
#include "isocloud/runtime/surface_compiler.h"

namespace isocloud::cli {

struct ReplSession::Computed {
  FormulaOptions formula;  // what `surface` was loaded from
  LoadedFormula surface;
  EngineSettings engine;  // what `cloud` was computed with
  runtime::EngineOptions options;
  std::unique_ptr<runtime::SurfaceFunctions> functions;
  std::string functions_test;  // the exclusion test `functions` were compiled for
  std::unique_ptr<runtime::PointCloud> cloud;
};

namespace {

constexpr const char* help_text = R"(Commands:
  surface NAME|FORMULA|FILE   the surface to explore (also: formula)
  param NAME=VALUE            give a parameter a value; 'param clear' forgets them all
  set OPTION VALUE            any option of 'isocloud render': depth, box, test, no-prune,
                              render-point, closeness, threads, max-points, size, view,
                              look-from, orthographic, fov, aa, color-by, clip, clip-box,
                              front, back, singular, background, splat
                              ('none' switches off color-by, clip, clip-box, look-from
                              and distance)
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

bool same(const FormulaOptions& a, const FormulaOptions& b) { return a.formula == b.formula && a.defines == b.defines; }

}  // namespace

ReplSession::ReplSession(std::ostream& out) : out_(out) { formula_.formula = "sphere"; }

ReplSession::~ReplSession() = default;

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
    show();
  } else {
    throw std::runtime_error("unknown command '" + command + "' (see 'help')");
  }
  return true;
}

void ReplSession::set_surface(const std::string& formula) {
  FormulaOptions next = formula_;
  next.formula = formula;
  LoadedFormula loaded = load(next);  // throws before anything changes
  formula_ = next;
  out_ << "surface: " << (loaded.surface.title.empty() ? formula : loaded.surface.title) << "\n";
}

void ReplSession::set_parameter(const std::string& assignment) {
  FormulaOptions next = formula_;
  if (assignment == "clear") {
    next.defines.clear();
  } else {
    next.defines.push_back(assignment);
  }
  load(next);
  formula_ = next;
}

// `set NAME VALUE` is `--NAME=VALUE` to the options of `isocloud render`, so
// that every check of the command applies; a refused value changes nothing.
void ReplSession::set_option(const std::vector<std::string>& words) {
  if (words.size() < 3) throw std::runtime_error("set: expected an option and a value, such as 'set depth 8' (see 'help')");
  std::string value = words[2];
  for (std::size_t i = 3; i < words.size(); ++i) value += " " + words[i];
  EngineSettings engine = engine_;
  RenderSettings render = render_;
  // Settings that 'none' switches off, which no command-line value can say.
  const std::map<std::string, std::string*> clearable = {{"color-by", &render.color_by}, {"clip", &render.clip},
                                                         {"clip-box", &render.clip_box}, {"look-from", &render.look_from}};
  if (value == "none" && clearable.contains(words[1])) {
    clearable.at(words[1])->clear();
  } else if (value == "none" && words[1] == "distance") {
    render.distance = 0;
  } else {
    CLI::App parser;
    engine.add_to(parser);
    render.add_to(parser);
    try {
      parser.parse(std::vector<std::string>{"--" + words[1] + "=" + value});
    } catch (const CLI::ParseError& e) {
      throw std::runtime_error("set " + words[1] + ": " + e.what());
    }
  }
  render.check();
  if (!engine.box.empty()) engine_box(engine.box, {});
  engine_ = engine;
  render_ = render;
}

LoadedFormula& ReplSession::surface() {
  if (!computed_ || !same(computed_->formula, formula_)) {
    auto next = std::make_unique<Computed>();
    next->formula = formula_;
    next->surface = load(formula_);
    computed_ = std::move(next);
  }
  return computed_->surface;
}

const runtime::PointCloud& ReplSession::cloud(bool& reused) {
  LoadedFormula& f = surface();
  Computed& c = *computed_;
  reused = c.cloud && c.engine == engine_;
  if (reused) return *c.cloud;
  if (!c.functions || c.functions_test != engine_.test) {
    c.functions = std::make_unique<runtime::SurfaceFunctions>(
        runtime::compile_surface(f.graph, f.root, *runtime::parse_exclusion_test(engine_.test)));
    c.functions_test = engine_.test;
  }
  const runtime::EngineOptions options = engine_options(engine_, f.surface.box);
  auto cloud = std::make_unique<runtime::PointCloud>(run_engine(*c.functions, options, "the session goes on"));
  c.cloud = std::move(cloud);
  c.engine = engine_;
  c.options = options;
  return *c.cloud;
}

void ReplSession::render(const std::string& output) {
  bool reused = false;
  const runtime::PointCloud& points = cloud(reused);
  const RenderSummary summary = render_to_file(computed_->surface, points, computed_->options, render_, output, engine_.threads);
  out_ << output << ": " << points.points.size() << " points ("
       << (reused ? "reused the point cloud" : "engine " + format_seconds(points.stats.seconds)) << "), render "
       << format_seconds(summary.seconds) << "\n";
}

void ReplSession::write_points(const std::string& output) {
  bool reused = false;
  const runtime::PointCloud& points = cloud(reused);
  runtime::write_ply(points.points, output, false);
  out_ << output << ": " << points.points.size() << " points\n";
}

void ReplSession::print_stats() {
  if (!computed_ || !computed_->cloud) throw std::runtime_error("stats: no point cloud yet (try 'render FILE')");
  const runtime::EngineStats& s = computed_->cloud->stats;
  out_ << computed_->cloud->points.size() << " points in " << format_seconds(s.seconds) << "; " << s.plotting_nodes
       << " plotting nodes, " << s.pruned << " pruned" << (s.stopped == runtime::StopReason::Finished ? "" : "; stopped: " + stop_reason_text(s.stopped)) << "\n";
  for (std::size_t d = 0; d < s.depths.size(); ++d)
    out_ << "  depth " << d << ": " << s.depths[d].nodes << " nodes, " << s.depths[d].interval_evaluations
         << " exclusion tests, " << s.depths[d].point_evaluations << " point evaluations\n";
}

void ReplSession::evaluate(const std::string& text) {
  LoadedFormula& f = surface();
  const std::array<double, 3> p = parse_point(text, "eval");
  const ir::Gradient g = ir::gradient(f.graph, f.root);
  out_ << "f = " << format_value(ir::evaluate(f.graph, f.root, p[0], p[1], p[2])) << ", grad = "
       << format_value(ir::evaluate(f.graph, g[0], p[0], p[1], p[2])) << ", "
       << format_value(ir::evaluate(f.graph, g[1], p[0], p[1], p[2])) << ", "
       << format_value(ir::evaluate(f.graph, g[2], p[0], p[1], p[2])) << "\n";
}

void ReplSession::differentiate(const std::vector<std::string>& words) {
  if (words.size() < 2 || words.size() > 3) throw std::runtime_error("diff: expected WRT [X,Y,Z] (see 'help')");
  LoadedFormula& f = surface();
  ir::Differentiator d(f.graph);
  for (const DerivativeComponent& c : derivative_components(d, f.root, words[1])) {
    if (words.size() == 3) {
      const std::array<double, 3> p = parse_point(words[2], "diff");
      out_ << format_value(ir::evaluate(f.graph, c.node, p[0], p[1], p[2]));
    } else {
      out_ << ir::to_formula(f.graph, c.node, " ");
    }
    out_ << (c.label.empty() ? "" : "  # " + c.label) << "\n";
  }
}

void ReplSession::show() const {
  out_ << "surface " << formula_.formula << "\n";
  for (const std::string& d : formula_.defines) out_ << "param " << d << "\n";
  out_ << "depth " << engine_.depth << ", test " << engine_.test << (engine_.no_prune ? ", no pruning" : "")
       << ", box " << (engine_.box.empty() ? "(the surface's)" : engine_.box) << "\n";
  out_ << "size " << render_.size << ", view " << (render_.view.empty() ? "(the surface's)" : render_.view)
       << (render_.look_from.empty() ? "" : ", look-from " + render_.look_from)
       << (render_.distance > 0 ? ", distance " + format_value(render_.distance) : "") << ", aa "
       << render_.aa << ", front " << render_.front << ", back " << render_.back
       << (render_.color_by.empty() ? "" : ", color-by " + render_.color_by)
       << (render_.clip.empty() ? "" : ", clip " + render_.clip)
       << (render_.clip_box.empty() ? "" : ", clip-box " + render_.clip_box) << "\n";
}

}  // namespace isocloud::cli
