// Contour lines g = c on the drawn surface, the paper's Section V: marked
// per pass in the frame buffer, so that the shading draws them in every
// jittered pass and averaging the passes antialiases them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <array>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "isocloud/render/camera.h"
#include "isocloud/render/color.h"
#include "isocloud/render/drawing.h"
#include "isocloud/render/frame_buffer.h"
#include "isocloud/runtime/surface_functions.h"

namespace isocloud::render {

// Image space (Fig. 13): g at the surface seen at each pixel. Object space
// (Fig. 14): g over the plotting node's polygon, and a level drawn only in
// nodes whose polygon it crosses (min <= c <= max over the vertices).
enum class ContourSpace { Image, Object };

// g over one plotting node's polygon: the least-squares linear model about
// the cloud point (value there, gradient in the polygon's plane) and the
// least and greatest g at the polygon's vertices (NaN: none known).
struct NodeField {
  float value = 0;
  float gradient[3] = {0, 0, 0};
  float min = 0, max = 0;
};

// out[i] = g(x[i], y[i], z[i]) for i < n, NaN where g is undefined; called
// from several threads at once on disjoint ranges.
using FieldBatch = runtime::PointBatch;

struct ContourLines {
  std::string label;  // what the key calls the field
  ContourSpace space = ContourSpace::Image;
  std::vector<double> levels;
  double width = 1.5;  // pixels, at any depth and zoom
  Rgb color = parse_color("black");
  FieldBatch field;              // image space
  std::vector<NodeField> nodes;  // object space: one per cloud point
  // The drawing's points from `moved_from` on are copies moved by
  // `moved_by` (an exploded view): `field` is evaluated where they came from.
  std::size_t moved_from = std::numeric_limits<std::size_t>::max();
  std::array<double, 3> moved_by{};
};

// Fills frame.contour: at each pixel showing a non-singular point of the first surface,
// 1 + the index in `contours` of the first line within half its width of
// the pixel centre, otherwise 0. A pixel's distance to level c is
// |v - c| / |screen gradient of v|, v the field at the pixel's point on its
// source point's tangent plane, the gradient taken between neighbouring
// pixels of the same sheet (a depth jump of more than two nodes is a
// silhouette). Object-space lines need nodes.size() == the drawing's
// points; throws std::invalid_argument otherwise. Runs on the calling task
// arena's threads.
void mark_contours(const Drawing& drawing, const Camera& camera, std::span<const ContourLines> contours, FrameBuffer& frame);

}  // namespace isocloud::render
