#include "engine_options.h"

#include <stdexcept>

#include "interruption.h"
#include "isocloud/parser/surface_file.h"

namespace isocloud::cli {

void EngineSettings::add_to(CLI::App& command) {
  command.add_option("--depth", depth, "plot depth: 2^depth cells along each side of the box")->check(CLI::Range(runtime::min_plot_depth, runtime::max_plot_depth));
  command.add_option("--box", box, "the box: x0,x1 (a cube) or x0,x1,y0,y1,z0,z1; default the surface's")->type_name("BOX");
  command.add_option("--test", test, "exclusion test")->check(CLI::IsMember({"interval", "affine", "mvf"}));
  command.add_flag("--no-prune", no_prune, "keep every node the exclusion test cannot exclude");
  command.add_option("--render-point", render_point, "node centre or polygon centroid")
      ->check(CLI::IsMember({"center", "centroid"}));
  command.add_option("--closeness", closeness, "pruning's measure of closeness: |f| or |f|/|grad f|")
      ->check(CLI::IsMember({"value", "distance"}));
  command.add_option("--threads", threads, "threads (default: all cores)")->check(CLI::Range(1, 1024));
  command.add_option("--max-points", max_points, "stop with a partial cloud beyond this many points")
      ->check(CLI::Range(std::size_t{1}, runtime::max_point_budget));
}

runtime::Box engine_box(const std::string& option, const parser::Box& surface_box) {
  const parser::Box box = option.empty() ? surface_box
                                         : parser::parse_box(parser::make_source("--box", option), {0, option.size()});
  return runtime::Box{box.lo, box.hi};
}

runtime::EngineOptions engine_options(const EngineSettings& s, const parser::Box& surface_box) {
  runtime::EngineOptions options;
  options.box = engine_box(s.box, surface_box);
  options.depth = s.depth;
  options.prune = !s.no_prune;
  options.render_point = s.render_point == "center" ? runtime::RenderPoint::Center : runtime::RenderPoint::Centroid;
  options.closeness = s.closeness == "distance" ? runtime::Closeness::Distance : runtime::Closeness::Value;
  options.threads = s.threads;
  options.max_points = s.max_points;
  return options;
}

std::string stop_reason_text(runtime::StopReason reason) {
  switch (reason) {
    case runtime::StopReason::Finished: return "";
    case runtime::StopReason::Cancelled: return "cancelled";
    case runtime::StopReason::PointBudget: return "--max-points reached";
  }
  return "";
}

runtime::PointCloud run_engine(const runtime::SurfaceFunctions& surface, runtime::EngineOptions options,
                               const std::string& on_interrupt) {
  const Interruption interruption;
  options.cancel = interruption.flag();
  options.progress = progress_bar("subdividing");
  runtime::PointCloud cloud = runtime::generate(surface, options);
  finish_progress();
  if (cloud.stats.stopped == runtime::StopReason::Cancelled) throw std::runtime_error("interrupted; " + on_interrupt);
  return cloud;
}

}  // namespace isocloud::cli
