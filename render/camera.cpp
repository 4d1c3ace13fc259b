#include "isocloud/render/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace isocloud::render {

namespace {

double radians(double degrees) { return degrees * std::numbers::pi / 180; }

}  // namespace

Framing parse_framing(const std::string& text) {
  if (text == "points") return Framing::Points;
  if (text == "box") return Framing::Box;
  throw std::invalid_argument("unknown framing '" + text + "': give points or box");
}

Camera::Camera(const runtime::Box& framed, const ViewOptions& view, int right_margin)
    : orthographic_(view.orthographic), centre_x_(0.5 * (view.width - right_margin)), centre_y_(0.5 * view.height),
      width_(view.width), height_(view.height) {
  if (view.width < 1 || view.height < 1) throw std::invalid_argument("the image size must be at least 1x1");
  if (right_margin < 0 || right_margin >= view.width) throw std::invalid_argument("the margin must leave some of the image");
  const glm::dvec3 lo(framed.lo[0], framed.lo[1], framed.lo[2]), hi(framed.hi[0], framed.hi[1], framed.hi[2]);
  const glm::dvec3 target = view.look_at ? glm::dvec3((*view.look_at)[0], (*view.look_at)[1], (*view.look_at)[2]) : 0.5 * (lo + hi);
  const double radius = 0.5 * glm::length(hi - lo);  // of the box's bounding sphere
  const double half_fov = radians(view.fov) / 2;
  if (!(half_fov > 0 && half_fov < std::numbers::pi / 2)) throw std::invalid_argument("the field of view must be in (0, 180) degrees");
  glm::dvec3 direction;  // from the target to the eye
  double distance = 0;
  if (view.look_from) {
    const glm::dvec3 from((*view.look_from)[0], (*view.look_from)[1], (*view.look_from)[2]);
    distance = glm::length(from - target);
    if (!(distance > 0)) throw std::invalid_argument("the eye must not be at the point it looks at (the framed box's centre)");
    direction = (from - target) / distance;
  } else {
    const double az = radians(view.azimuth), el = radians(view.elevation);
    direction = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
    distance = view.distance > 0 ? view.distance : radius / std::sin(half_fov);
  }
  const double looked_at_height = 2 * distance * std::tan(half_fov);
  // In parallel projection only the direction counts: the eye stays clear of the box.
  if (view.orthographic)
    distance = view.look_at ? std::max(distance, radius / std::sin(half_fov) + glm::length(target - 0.5 * (lo + hi)))
                            : radius / std::sin(half_fov);
  eye_ = target + distance * direction;
  forward_ = -direction;
  // z is up, unless the view looks along it.
  const glm::dvec3 world_up = std::abs(forward_.z) > 0.999 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
  right_ = glm::normalize(glm::cross(forward_, world_up));
  up_ = glm::cross(right_, forward_);
  if (!view.look_at) {
    fit(lo, hi, half_fov);
  } else if (orthographic_) {
    scale_ = 2 * centre_y_ / looked_at_height;
  } else {
    focal_ = centre_y_ / std::tan(half_fov);
  }
}

// The scale at which the box's eight corners fill the image left of the
// right margin, with a margin of their own:
// the view sets the direction and the perspective, the box the framing.
void Camera::fit(const glm::dvec3& lo, const glm::dvec3& hi, double half_fov) {
  double x_extent = 0, y_extent = 0;
  bool behind = false;
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 corner((c & 1) != 0 ? hi.x : lo.x, (c & 2) != 0 ? hi.y : lo.y, (c & 4) != 0 ? hi.z : lo.z);
    const glm::dvec3 q = corner - eye_;
    const double depth = glm::dot(q, forward_);
    behind = behind || !(depth > 0);
    const double k = orthographic_ ? 1 : 1 / depth;
    x_extent = std::max(x_extent, std::abs(k * glm::dot(q, right_)));
    y_extent = std::max(y_extent, std::abs(k * glm::dot(q, up_)));
  }
  const double margin = 0.94;
  const double fitted = margin * std::min(centre_x_ / x_extent, centre_y_ / y_extent);
  // An eye inside the box (a look-from point there) sees the field of view instead.
  if (orthographic_) {
    scale_ = fitted;
  } else {
    focal_ = behind ? std::min(centre_x_, centre_y_) / std::tan(half_fov) : fitted;
  }
}

Projected Camera::project(const glm::dvec3& p) const {
  const glm::dvec3 q = p - eye_;
  const double depth = glm::dot(q, forward_);
  const double k = orthographic_ ? scale_ : focal_ / depth;
  return {centre_x_ + k * glm::dot(q, right_), centre_y_ - k * glm::dot(q, up_), depth};
}

Ray Camera::ray(double px, double py) const {
  const double dx = px - centre_x_, dy = centre_y_ - py;
  if (orthographic_) return {eye_ + (dx / scale_) * right_ + (dy / scale_) * up_, forward_};
  return {eye_, glm::normalize(focal_ * forward_ + dx * right_ + dy * up_)};
}

glm::dvec3 Camera::towards_eye(const glm::dvec3& p) const {
  return orthographic_ ? -forward_ : glm::normalize(eye_ - p);
}

Camera Camera::jittered(double dx, double dy) const {
  Camera c = *this;
  c.centre_x_ += dx;
  c.centre_y_ += dy;
  return c;
}

}  // namespace isocloud::render
