// isocloud points SURFACE --depth D -o cloud.ply: the engine's point cloud.
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "command_support.h"
#include "commands.h"
#include "interruptible.h"
#include "isocloud/codegen/kernel_cache.h"
#include "isocloud/codegen/output_file.h"
#include "isocloud/runtime/ply_writer.h"
#include "points_request.h"

namespace isocloud::cli {

namespace {

struct PointsOptions {
  PointsRequest request;
  std::string output;
  bool ascii = false;
  std::string stats;
};

nlohmann::json compile_json() {
  const codegen::CompileStats stats = codegen::compile_stats();
  const codegen::KernelCacheSettings cache = codegen::kernel_cache_settings();
  return {{"seconds", stats.seconds},
          {"kernel_sets_from_cache", stats.cache_hits},
          {"kernel_sets_compiled", stats.compiled},
          {"cache", cache.enabled ? cache.folder.string() : "off: " + cache.why_disabled}};
}

void write_stats(const runtime::PointCloud& cloud, const std::string& path) {
  nlohmann::json depths = nlohmann::json::array();
  for (std::size_t d = 0; d < cloud.stats.depths.size(); ++d) {
    const runtime::DepthStats& s = cloud.stats.depths[d];
    depths.push_back({{"depth", d}, {"nodes", s.nodes}, {"interval_evaluations", s.interval_evaluations},
                      {"excluded_by_parent", s.excluded_by_parent}, {"point_evaluations", s.point_evaluations}});
  }
  const nlohmann::json j = {{"points", cloud.points.size()},
                            {"seconds", cloud.stats.seconds},
                            {"plotting_nodes", cloud.stats.plotting_nodes},
                            {"pruned", cloud.stats.pruned},
                            {"proven", cloud.stats.proven},
                            {"refuted", cloud.stats.refuted},
                            {"shared", cloud.stats.shared},
                            {"stopped", stop_reason_text(cloud.stats.stopped)},
                            {"compile", compile_json()},
                            {"depths", depths}};
  codegen::write_output(path, j.dump(2) + "\n");
}

void run_points(const PointsOptions& o) {
  if (!o.stats.empty()) refuse_same_output("-o", o.output, "--stats", o.stats);
  scene::Session session = make_session(o.request.threads);
  const PointsAnswer answer = interruptible(session, "nothing written", [&](scene::Session& s) { return compute_points(s, o.request, std::cerr); });
  const runtime::PointCloud& cloud = answer.cloud;
  runtime::write_ply(answer.points, o.output, o.ascii, answer.field);
  if (o.request.only != Only::All) std::cerr << "isocloud: wrote " << answer.points.size() << " of the points\n";
  if (!o.stats.empty()) write_stats(cloud, o.stats);
  std::cerr << "isocloud: " << cloud.points.size() << " points in " << cloud.stats.seconds << " s ("
            << cloud.stats.plotting_nodes << " plotting nodes, " << cloud.stats.pruned << " pruned)"
            << (cloud.stats.stopped == runtime::StopReason::Finished
                    ? ""
                    : "; stopped early: " + stop_reason_text(cloud.stats.stopped) + ", the cloud is partial")
            << "\n";
}

}  // namespace

void add_points_command(CLI::App& app) {
  auto o = std::make_shared<PointsOptions>();
  CLI::App* command = app.add_subcommand("points", "Subdivide the box into an octree and write the point cloud (PLY)");
  add_points_request_options(*command, o->request);
  command->add_option("-o,--output", o->output, "the PLY file to write (- for standard output)")->required();
  command->add_flag("--ascii", o->ascii, "write ASCII PLY instead of binary");
  command->add_option("--stats", o->stats, "also write statistics as JSON (- for standard output)")->type_name("FILE");
  command->callback([o] { run_points(*o); });
}

}  // namespace isocloud::cli
