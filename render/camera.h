// A camera fitted to a box: from any direction the box fills the image, so
// that one view setting suits every surface. The eye is far enough for the
// box's bounding sphere to lie within the field of view.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <glm/vec3.hpp>

#include "isocloud/runtime/surface_functions.h"

namespace isocloud::render {

// What the camera frames: the shown points (the box of their nodes) or the
// whole engine box.
enum class Framing { Points, Box };

// "points" or "box"; throws std::invalid_argument saying which are accepted.
Framing parse_framing(const std::string& text);

struct ViewOptions {
  double azimuth = 30;    // degrees about the z axis, from the x axis
  double elevation = 20;  // degrees above the xy plane
  bool orthographic = false;
  double fov = 30;                                // perspective: sets the eye's distance (degrees)
  double distance = 0;                            // perspective: eye to the framed box's centre; 0: fit the box
  std::optional<std::array<double, 3>> look_from;  // the eye, instead of azimuth, elevation and distance
  // The point looked at, instead of the framed box's centre; the view is
  // then not fitted to the box: the field of view spans the image's height
  // (orthographic: the height 2 d tan(fov/2) at the eye's distance d), as
  // an interactive viewer's camera does.
  std::optional<std::array<double, 3>> look_at;
  Framing framing = Framing::Points;
  int width = 1200, height = 1200;
};

struct Projected {
  double x, y;   // pixels, y downwards
  double depth;  // along the view direction; > 0 in front of the eye
};

struct Ray {
  glm::dvec3 origin;
  glm::dvec3 direction;  // unit length
};

class Camera {
 public:
  // Looks at the centre of `framed` and scales the view so that its eight
  // corners fill the image, less `right_margin` pixels on the right (kept
  // for a legend), with a small margin. Throws std::invalid_argument for an
  // empty image, a right margin outside [0, width), a field of view outside
  // (0, 180) degrees, or an eye at the box's centre.
  Camera(const runtime::Box& framed, const ViewOptions& view, int right_margin = 0);

  Projected project(const glm::dvec3& p) const;
  // The ray through the image position (px, py), pixel centres at +0.5:
  // every point origin + t direction (t > 0) projects back to (px, py). It
  // starts at the eye (orthographic: in the eye's plane).
  Ray ray(double px, double py) const;
  // Pixels per unit length at a depth, for sizing splats.
  double pixels_per_unit(double depth) const { return orthographic_ ? scale_ : focal_ / depth; }
  // The unit vector from p towards the eye.
  glm::dvec3 towards_eye(const glm::dvec3& p) const;
  // The same camera moved by a fraction of a pixel (jitter antialiasing).
  Camera jittered(double dx, double dy) const;

  const glm::dvec3& right() const { return right_; }
  const glm::dvec3& up() const { return up_; }
  const glm::dvec3& forward() const { return forward_; }
  const glm::dvec3& eye() const { return eye_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void fit(const glm::dvec3& lo, const glm::dvec3& hi, double half_fov);

  glm::dvec3 eye_, right_, up_, forward_;
  bool orthographic_;
  double focal_ = 0, scale_ = 0;  // perspective focal length in pixels; orthographic pixels per unit
  double centre_x_, centre_y_;
  int width_, height_;
};

}  // namespace isocloud::render
