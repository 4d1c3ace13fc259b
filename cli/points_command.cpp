// isocloud points SURFACE --depth D -o cloud.ply: the engine's point cloud.
#include <fstream>
#include <map>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "command_support.h"
#include "commands.h"
#include "interruptible.h"
#include "intersection_check.h"
#include "isocloud/runtime/ply_writer.h"
#include "scene_options.h"

namespace isocloud::cli {

namespace {

// Which of the cloud's points are written.
enum class Only { All, Surface, Curve, Contour, Singular };

struct PointsOptions {
  scene::Scene scene = scene::scene_of({});
  scene::Run run;
  int threads = 0;
  std::string output;
  bool ascii = false;
  std::string stats;
  Only only = Only::All;
};

bool wanted(const runtime::CloudPoint& p, Only only) {
  switch (only) {
    case Only::All: return true;
    case Only::Surface: return p.kind == runtime::ObjectKind::Surface;
    case Only::Curve: return p.kind == runtime::ObjectKind::Curve;
    case Only::Contour: return p.kind == runtime::ObjectKind::Contour;
    case Only::Singular: return p.kind == runtime::ObjectKind::Surface && (p.flags & runtime::Singular) != 0;
  }
  return false;
}

runtime::PointList chosen_points(const runtime::PointList& points, Only only) {
  runtime::PointList chosen;
  for (const runtime::CloudPoint& p : points) {
    if (wanted(p, only)) chosen.push_back(p);
  }
  return chosen;
}

void write_stats(const runtime::PointCloud& cloud, const std::string& path) {
  nlohmann::json depths = nlohmann::json::array();
  for (std::size_t d = 0; d < cloud.stats.depths.size(); ++d) {
    const runtime::DepthStats& s = cloud.stats.depths[d];
    depths.push_back({{"depth", d}, {"nodes", s.nodes}, {"interval_evaluations", s.interval_evaluations},
                      {"point_evaluations", s.point_evaluations}});
  }
  const nlohmann::json j = {{"points", cloud.points.size()},
                            {"seconds", cloud.stats.seconds},
                            {"plotting_nodes", cloud.stats.plotting_nodes},
                            {"pruned", cloud.stats.pruned},
                            {"stopped", stop_reason_text(cloud.stats.stopped)},
                            {"depths", depths}};
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

void run_points(const PointsOptions& o) {
  if (!o.stats.empty()) refuse_same_output("-o", o.output, "--stats", o.stats);
  scene::Session session = make_session(o.threads);
  // The contours first: their fields are parsed before the engine runs, and the cloud is kept for cloud().
  runtime::PointList contours;
  if (!o.scene.contours.empty())
    contours = interruptible(session, "nothing written", [&](scene::Session& s) { return s.contour_points(o.scene, o.run); });
  const scene::CloudResult result = interruptible(session, "nothing written", [&](scene::Session& s) { return s.cloud(o.scene, o.run); });
  check_intersections(session, o.scene, o.run, result, std::cerr);
  const runtime::PointCloud& cloud = result.cloud;
  if (o.only == Only::All && contours.empty()) {
    runtime::write_ply(cloud.points, o.output, o.ascii);
  } else {
    runtime::PointList chosen = chosen_points(cloud.points, o.only);
    for (const runtime::CloudPoint& p : contours) {
      if (wanted(p, o.only)) chosen.push_back(p);
    }
    runtime::write_ply(chosen, o.output, o.ascii);
    if (o.only != Only::All) std::cerr << "isocloud: wrote " << chosen.size() << " of the points\n";
  }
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
  add_surface_options(*command, o->scene.surfaces.front());
  add_curve_options(*command, o->scene);
  add_box_option(*command, o->scene);
  add_run_options(*command, o->run, o->threads);
  add_contour_options(*command, o->scene);
  command->add_option("-o,--output", o->output, "the PLY file to write")->required();
  command->add_flag("--ascii", o->ascii, "write ASCII PLY instead of binary");
  const std::map<std::string, Only> only = {
      {"surface", Only::Surface}, {"curve", Only::Curve}, {"contour", Only::Contour}, {"singular", Only::Singular}};
  command
      ->add_option_function<std::string>(
          "--only", [o, only](const std::string& name) { o->only = only.at(name); },
          "write only the surfaces' points, the curves', the contours' or the surfaces' singular points")
      ->check(CLI::IsMember(only))
      ->type_name("surface|curve|contour|singular");
  command->add_option("--stats", o->stats, "also write statistics as JSON")->type_name("FILE");
  command->callback([o] { run_points(*o); });
}

}  // namespace isocloud::cli
