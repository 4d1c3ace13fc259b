#include "points_request.h"

#include <cmath>
#include <map>

#include "intersection_check.h"
#include "scene_options.h"

namespace isocloud::cli {

namespace {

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

// The wanted points of the cloud, then of the contours, with their field values.
void choose(PointsAnswer& answer, const runtime::PointList& contours, Only only) {
  const runtime::PointList& points = answer.cloud.points;
  std::vector<float> field;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!wanted(points[i], only)) continue;
    answer.chosen.push_back(points[i]);
    if (!answer.field.empty()) field.push_back(answer.field[i]);
  }
  for (const runtime::CloudPoint& p : contours) {
    if (!wanted(p, only)) continue;
    answer.chosen.push_back(p);
    if (!answer.field.empty()) field.push_back(std::nanf(""));
  }
  if (!answer.field.empty()) answer.field = std::move(field);
  answer.points = answer.chosen;
}

}  // namespace

void add_points_request_options(CLI::App& command, PointsRequest& request) {
  add_surface_options(command, request.scene.surfaces.front());
  add_curve_options(command, request.scene);
  add_box_option(command, request.scene);
  add_region_option(command, request.run);
  add_run_options(command, request.run, request.threads);
  add_contour_options(command, request.scene);
  add_color_by_option(command, request.scene);
  const std::map<std::string, Only> only = {
      {"surface", Only::Surface}, {"curve", Only::Curve}, {"contour", Only::Contour}, {"singular", Only::Singular}};
  command
      .add_option_function<std::string>(
          "--only", [&request, only](const std::string& name) { request.only = only.at(name); },
          "write only the surfaces' points, the curves', the contours' or the surfaces' singular points")
      ->check(CLI::IsMember(only))
      ->type_name("surface|curve|contour|singular");
}

PointsAnswer compute_points(scene::Session& session, const PointsRequest& request, std::ostream& notes) {
  const scene::Scene& scene = request.scene;
  // The contours first: their fields are parsed before the engine runs, and the cloud is kept for cloud().
  runtime::PointList contours;
  if (!scene.contours.empty()) contours = session.contour_points(scene, request.run);
  const scene::CloudResult result = session.cloud(scene, request.run);
  check_intersections(session, scene, request.run, result, notes);
  PointsAnswer answer{result.cloud, result.box, result.reused, {}, result.cloud.points, {}, 0, {}};
  if (!scene.contours.empty()) answer.contour_levels = session.drawn_levels(scene, request.run);
  if (scene.color_by) {
    const scene::FieldResult field = session.color_field(scene, request.run);
    answer.field = field.values;
    answer.field_range = field.range;
  }
  if (request.only != Only::All || !contours.empty()) choose(answer, contours, request.only);
  return answer;
}

}  // namespace isocloud::cli
