#include "isocloud/render/drawing.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

namespace isocloud::render {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();
const runtime::Box empty_box{{infinity, infinity, infinity}, {-infinity, -infinity, -infinity}};

runtime::Box hull(runtime::Box a, const runtime::Box& b) {
  for (std::size_t k = 0; k < 3; ++k) {
    a.lo[k] = std::min(a.lo[k], b.lo[k]);
    a.hi[k] = std::max(a.hi[k], b.hi[k]);
  }
  return a;
}

// The bounding box of the shown points' nodes; empty_box where none is shown.
runtime::Box shown_nodes(const Drawing& drawing) {
  const auto over = [&](const tbb::blocked_range<std::size_t>& range, runtime::Box box) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const float* p = drawing.points[i].position;
      // A NaN would poison the minimum and maximum.
      if (!drawing.shown(i) || !(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) continue;
      const double half = 0.5 * drawing.node_side(i);
      box = hull(box, {{p[0] - half, p[1] - half, p[2] - half}, {p[0] + half, p[1] + half, p[2] + half}});
    }
    return box;
  };
  return tbb::parallel_reduce(tbb::blocked_range<std::size_t>(0, drawing.points.size(), 16384), empty_box, over, hull);
}

}  // namespace

double Drawing::node_side(std::size_t i) const { return std::ldexp(box_side, -points[i].depth); }

Drawing drawing_of(const runtime::PointCloud& cloud, const runtime::Box& box) { return drawing_of(cloud.points, box); }

Drawing drawing_of(const runtime::PointList& points, const runtime::Box& box) {
  double side = 0;
  for (std::size_t a = 0; a < 3; ++a) side = std::max(side, box.hi[a] - box.lo[a]);
  return {points, side, box, {}, {}, 1};
}

runtime::Box framed_box(const Drawing& drawing, Framing framing) {
  if (framing == Framing::Box) return drawing.box;
  const runtime::Box shown = shown_nodes(drawing);
  return shown.lo[0] <= shown.hi[0] ? shown : drawing.box;
}

}  // namespace isocloud::render
