// What `isocloud points` computes, apart from where it writes it: the
// scene, the run and which points, parsed from the same options by the
// command and by the viewer's server (GET /cloud.ply), so that both give
// the same points for the same request.
#pragma once

#include <iosfwd>
#include <span>
#include <vector>

#include <CLI/CLI.hpp>

#include "isocloud/scene/session.h"

namespace isocloud::cli {

// Which of the cloud's points are written.
enum class Only { All, Surface, Curve, Contour, Singular };

struct PointsRequest {
  scene::Scene scene = scene::scene_of({});
  scene::Run run;
  int threads = 0;
  Only only = Only::All;
};

// The options of a points request: the surface, curves, box, region, run,
// contours, --color-by and --only.
void add_points_request_options(CLI::App& command, PointsRequest& request);

struct PointsAnswer {
  const runtime::PointCloud& cloud;  // the engine's run
  runtime::Box box;                  // the box it ran in
  bool reused;                       // the session's memoised cloud: no engine ran
  runtime::PointList chosen;         // the points to write, where they are not the cloud's own
  std::span<const runtime::CloudPoint> points;  // the points to write: the cloud's, or `chosen`
  std::vector<float> field;  // with --color-by: its value at each point (NaN off the first surface)
  double field_range = 0;
  std::vector<std::vector<double>> contour_levels;  // each contour's levels, given or chosen on this cloud
};

// Computes the request on `session` (its cancel flag and progress as set),
// writing what check_intersections says to `notes`. The answer refers to
// the session's kept cloud: it is valid until the session's next cloud.
PointsAnswer compute_points(scene::Session& session, const PointsRequest& request, std::ostream& notes);

}  // namespace isocloud::cli
