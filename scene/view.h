// How to picture a scene: camera, colours and antialiasing. A plain value:
// comparable, hashable; a changed view re-renders the kept point cloud.
#pragma once

#include <array>
#include <optional>

#include "isocloud/render/camera.h"
#include "isocloud/render/color.h"

namespace isocloud::scene {

// What makes the picture: the cloud's points splatted (the paper's method),
// or interval ray casting of the surfaces (its comparison, Table IV).
enum class Renderer { Points, Raycast };

struct View {
  int width = 1200, height = 1200;  // from render::min_image_side to render::max_image_side
  std::optional<std::array<double, 2>> direction;  // azimuth and elevation in degrees; empty: the surface's
  std::optional<std::array<double, 3>> look_from;  // the eye, instead of the direction
  std::optional<std::array<double, 3>> look_at;    // the point looked at, unfitted (render::ViewOptions::look_at)
  bool orthographic = false;
  double fov = 30;      // degrees
  double distance = 0;  // eye to the framed centre; 0: from the field of view
  render::Framing framing = render::Framing::Points;
  int antialias = 1;  // jittered passes, up to render::max_antialias
  double splat = 1;   // splat side over the projected node diagonal
  render::Rgb front = render::parse_color("gold");
  render::Rgb back = render::parse_color("steelblue");
  render::Rgb singular = render::parse_color("crimson");
  render::Rgb curve = render::parse_color("black");
  render::Rgb background = render::parse_color("white");
  render::Rgb show_front = render::parse_color("#c4ecf2");  // pale cyan: the other shown surfaces' (Scene::shown)
  render::Rgb show_back = render::parse_color("#8cb4c4");
  Renderer renderer = Renderer::Points;
  double eps = 1e-9;  // ray casting: the width along the ray to which roots are isolated
  bool operator==(const View&) const = default;
};

}  // namespace isocloud::scene
