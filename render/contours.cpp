#include "isocloud/render/contours.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace isocloud::render {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

glm::dvec3 vec(const float* v) { return {v[0], v[1], v[2]}; }

// Each surface pixel's point: its camera ray met with the source point's
// tangent plane, so that g varies across a splat instead of being constant
// on it. The point itself where the normal is undefined or the ray grazes,
// and never further from it than two node diagonals (a splat reaches half a
// diagonal on the screen, which is further on a plane seen at a slant).
class SurfacePixels {
 public:
  SurfacePixels(const Drawing& drawing, const Camera& camera, const FrameBuffer& frame)
      : frame_(frame), at_(frame.size()), depth_(frame.size(), nan) {
    tbb::parallel_for(0, frame.height, [&](int y) {
      for (int x = 0; x < frame.width; ++x) place(drawing, camera, x, y);
    });
  }

  bool surface(std::size_t i) const { return !std::isnan(depth_[i]); }
  const glm::dvec3& at(std::size_t i) const { return at_[i]; }
  double depth(std::size_t i) const { return depth_[i]; }

 private:
  void place(const Drawing& drawing, const Camera& camera, int x, int y) {
    const std::size_t i = frame_.index(x, y);
    // Contours are drawn on the first surface alone, whose fields they are, and
    // not on its singular points: a ray or a crossing keeps its own colour.
    if (frame_.empty_at(i)) return;
    const runtime::CloudPoint& point = drawing.points[frame_.source(i)];
    if (point.kind != runtime::ObjectKind::Surface || point.object != 0 || (point.flags & runtime::Singular) != 0) return;
    const glm::dvec3 p = vec(point.position), n = vec(point.normal);
    const Ray ray = camera.ray(x + 0.5, y + 0.5);
    const double facing = glm::dot(ray.direction, n), reach = 2 * std::sqrt(3.0) * drawing.node_side(frame_.source(i));
    glm::dvec3 q = p;
    if (std::abs(facing) > 0.05 * std::sqrt(glm::dot(n, n))) {
      const glm::dvec3 hit = ray.origin + (glm::dot(p - ray.origin, n) / facing) * ray.direction;
      const double off = glm::length(hit - p);
      q = off <= reach ? hit : p + (reach / off) * (hit - p);
    }
    at_[i] = q;
    depth_[i] = glm::dot(q - camera.eye(), camera.forward());
  }

  const FrameBuffer& frame_;
  std::vector<glm::dvec3> at_;
  std::vector<double> depth_;
};

// The field at every surface pixel (NaN elsewhere), in batches of rows.
std::vector<double> image_values(const ContourLines& lines, const SurfacePixels& pixels, const FrameBuffer& frame) {
  std::vector<double> v(frame.size(), nan);
  tbb::parallel_for(tbb::blocked_range<int>(0, frame.height, 8), [&](const tbb::blocked_range<int>& rows) {
    std::vector<std::size_t> index;
    std::vector<double> x, y, z;
    for (int row = rows.begin(); row != rows.end(); ++row) {
      for (int col = 0; col < frame.width; ++col) {
        const std::size_t i = frame.index(col, row);
        if (!pixels.surface(i)) continue;
        const bool copy = frame.source(i) >= lines.moved_from;
        index.push_back(i);
        x.push_back(pixels.at(i).x - (copy ? lines.moved_by[0] : 0));
        y.push_back(pixels.at(i).y - (copy ? lines.moved_by[1] : 0));
        z.push_back(pixels.at(i).z - (copy ? lines.moved_by[2] : 0));
      }
    }
    std::vector<double> out(index.size());
    if (!index.empty()) lines.field(index.size(), x.data(), y.data(), z.data(), out.data());
    for (std::size_t k = 0; k < index.size(); ++k) v[index[k]] = out[k];
  });
  return v;
}

// The node's linear model at every surface pixel.
std::vector<double> object_values(const ContourLines& lines, const SurfacePixels& pixels, const Drawing& drawing,
                                  const FrameBuffer& frame) {
  std::vector<double> v(frame.size(), nan);
  tbb::parallel_for(std::size_t{0}, v.size(), [&](std::size_t i) {
    if (!pixels.surface(i)) return;
    const std::uint32_t s = frame.source(i);
    const NodeField& node = lines.nodes[s];
    v[i] = node.value + glm::dot(vec(node.gradient), pixels.at(i) - vec(drawing.points[s].position));
  });
  return v;
}

// Draws one contour field's lines into frame.contour as `mark`.
class LineMarker {
 public:
  LineMarker(const ContourLines& lines, const SurfacePixels& pixels, const Drawing& drawing, const Camera& camera,
             const FrameBuffer& frame)
      : lines_(lines), pixels_(pixels), drawing_(drawing), camera_(camera), frame_(frame),
        v_(lines.space == ContourSpace::Image ? image_values(lines, pixels, frame) : object_values(lines, pixels, drawing, frame)) {}

  bool on_line(int x, int y) const {
    const std::size_t i = frame_.index(x, y);
    if (std::isnan(v_[i])) return false;
    const double side = drawing_.node_side(frame_.source(i));
    const double gx = difference(i, x > 0 ? i - 1 : i, x + 1 < frame_.width ? i + 1 : i, side);
    const double gy = difference(i, y > 0 ? i - static_cast<std::size_t>(frame_.width) : i,
                                 y + 1 < frame_.height ? i + static_cast<std::size_t>(frame_.width) : i, side);
    const double slope = std::hypot(gx, gy);  // per pixel
    for (double c : lines_.levels) {
      if (lines_.space == ContourSpace::Object && !crosses_node(i, c)) continue;
      if (std::abs(v_[i] - c) <= 0.5 * lines_.width * slope) return true;
    }
    return false;
  }

 private:
  bool same_sheet(std::size_t i, std::size_t j, double side) const {
    return j != i && !std::isnan(v_[j]) && std::abs(pixels_.depth(j) - pixels_.depth(i)) <= 2 * side;
  }

  // The field's change per pixel between i's neighbours before and after it
  // along one axis (one-sided where one of them is off the sheet).
  double difference(std::size_t i, std::size_t before, std::size_t after, double side) const {
    const bool b = same_sheet(i, before, side), a = same_sheet(i, after, side);
    if (a && b) return 0.5 * (v_[after] - v_[before]);
    if (a) return v_[after] - v_[i];
    if (b) return v_[i] - v_[before];
    return 0;
  }

  // The level crosses the node's polygon, its range widened by the line's
  // half width and by the pixel's distance from the point: splats overlap
  // (each is a node's diagonal wide), so a node's crossing may be hidden
  // under its neighbours' splats, whose linear models carry it on.
  bool crosses_node(std::size_t i, double c) const {
    const std::uint32_t s = frame_.source(i);
    const NodeField& node = lines_.nodes[s];
    const double off = glm::length(pixels_.at(i) - vec(drawing_.points[s].position));
    const double reach = 0.5 * lines_.width / camera_.pixels_per_unit(pixels_.depth(i)) + off;
    const double margin = reach * glm::length(vec(node.gradient));
    return node.min - margin <= c && c <= node.max + margin;
  }

  const ContourLines& lines_;
  const SurfacePixels& pixels_;
  const Drawing& drawing_;
  const Camera& camera_;
  const FrameBuffer& frame_;
  std::vector<double> v_;
};

}  // namespace

void mark_contours(const Drawing& drawing, const Camera& camera, std::span<const ContourLines> contours, FrameBuffer& frame) {
  if (contours.empty()) {
    frame.contour.clear();
    return;
  }
  frame.contour.assign(frame.size(), 0);
  for (const ContourLines& lines : contours) {
    if (lines.space == ContourSpace::Object && lines.nodes.size() != drawing.points.size())
      throw std::invalid_argument("object-space contours need a node field for every point");
  }
  const SurfacePixels pixels(drawing, camera, frame);
  for (std::size_t k = contours.size(); k-- > 0;) {
    const LineMarker marker(contours[k], pixels, drawing, camera, frame);
    const auto mark = static_cast<std::uint8_t>(k + 1);
    tbb::parallel_for(0, frame.height, [&](int y) {
      for (int x = 0; x < frame.width; ++x) {
        if (marker.on_line(x, y)) frame.contour[frame.index(x, y)] = mark;
      }
    });
  }
}

}  // namespace isocloud::render
