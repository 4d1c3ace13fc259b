// isocloud points SURFACE --depth D -o cloud.ply: the engine's point cloud.
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "formula_options.h"
#include "interruption.h"
#include "isocloud/parser/surface_file.h"
#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/ply_writer.h"
#include "isocloud/runtime/surface_compiler.h"

namespace isocloud::cli {

namespace {

struct PointsOptions {
  FormulaOptions formula;
  int depth = 9;
  std::string box;
  std::string test = "interval";
  bool no_prune = false;
  std::string render_point = "centroid";
  std::string closeness = "value";
  int threads = 0;
  std::size_t max_points = 50'000'000;
  std::string output;
  bool ascii = false;
  std::string stats;
};

// The --box option, or else the surface's own box.
runtime::Box engine_box(const std::string& option, const parser::Box& surface_box) {
  const parser::Box box = option.empty() ? surface_box
                                         : parser::parse_box(parser::make_source("--box", option), {0, option.size()});
  return runtime::Box{box.lo, box.hi};
}

void write_stats(const runtime::PointCloud& cloud, const std::string& path) {
  nlohmann::json depths = nlohmann::json::array();
  for (std::size_t d = 0; d < cloud.stats.depths.size(); ++d) {
    const runtime::DepthStats& s = cloud.stats.depths[d];
    depths.push_back({{"depth", d}, {"nodes", s.nodes}, {"interval_evaluations", s.interval_evaluations},
                      {"point_evaluations", s.point_evaluations}});
  }
  const nlohmann::json j = {{"points", cloud.points.size()},       {"seconds", cloud.stats.seconds},
                            {"plotting_nodes", cloud.stats.plotting_nodes}, {"pruned", cloud.stats.pruned},
                            {"stopped", cloud.stats.stopped},       {"depths", depths}};
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

void run_points(const PointsOptions& o) {
  LoadedFormula f = load(o.formula);
  runtime::EngineOptions options;
  options.box = engine_box(o.box, f.surface.box);
  options.depth = o.depth;
  options.prune = !o.no_prune;
  options.render_point = o.render_point == "center" ? runtime::RenderPoint::Center : runtime::RenderPoint::Centroid;
  options.closeness = o.closeness == "distance" ? runtime::Closeness::Distance : runtime::Closeness::Value;
  options.threads = o.threads;
  options.max_points = o.max_points;
  const Interruption interruption;
  options.cancel = interruption.flag();
  options.progress = progress_bar("subdividing");
  const auto surface = runtime::compile_surface(f.graph, f.root, *runtime::parse_exclusion_test(o.test));
  const runtime::PointCloud cloud = runtime::generate(surface, options);
  finish_progress();
  if (cloud.stats.stopped == "cancelled") throw std::runtime_error("interrupted; nothing written");
  runtime::write_ply(cloud.points, o.output, o.ascii);
  if (!o.stats.empty()) write_stats(cloud, o.stats);
  std::cerr << "isocloud: " << cloud.points.size() << " points in " << cloud.stats.seconds << " s ("
            << cloud.stats.plotting_nodes << " plotting nodes, " << cloud.stats.pruned << " pruned)"
            << (cloud.stats.stopped.empty() ? "" : "; stopped early: " + cloud.stats.stopped + ", the cloud is partial")
            << "\n";
}

}  // namespace

void add_points_command(CLI::App& app) {
  auto o = std::make_shared<PointsOptions>();
  CLI::App* command = app.add_subcommand("points", "Subdivide the box into an octree and write the point cloud (PLY)");
  o->formula.add_to(*command);
  command->add_option("--depth", o->depth, "plot depth: 2^depth cells along each side of the box")
      ->check(CLI::Range(2, 16));
  command->add_option("--box", o->box, "the box: x0,x1 (a cube) or x0,x1,y0,y1,z0,z1; default the surface's")
      ->type_name("BOX");
  command->add_option("--test", o->test, "exclusion test")->check(CLI::IsMember({"interval", "affine", "mvf"}));
  command->add_flag("--no-prune", o->no_prune, "keep every node the exclusion test cannot exclude");
  command->add_option("--render-point", o->render_point, "node centre or polygon centroid")
      ->check(CLI::IsMember({"center", "centroid"}));
  command->add_option("--closeness", o->closeness, "pruning's measure of closeness: |f| or |f|/|grad f|")
      ->check(CLI::IsMember({"value", "distance"}));
  command->add_option("--threads", o->threads, "threads (default: all cores)")->check(CLI::Range(1, 1024));
  command->add_option("--max-points", o->max_points, "stop with a partial cloud beyond this many points")
      ->check(CLI::Range(std::size_t{1}, std::size_t{2'000'000'000}));
  command->add_option("-o,--output", o->output, "the PLY file to write")->required();
  command->add_flag("--ascii", o->ascii, "write ASCII PLY instead of binary");
  command->add_option("--stats", o->stats, "also write statistics as JSON")->type_name("FILE");
  command->callback([o] { run_points(*o); });
}

}  // namespace isocloud::cli
