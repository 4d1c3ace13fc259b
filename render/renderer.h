// Point splatting into a z-buffer with Phong shading and jitter
// antialiasing: the paper's way of turning the cloud into a picture.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "isocloud/render/camera.h"
#include "isocloud/render/color.h"
#include "isocloud/render/image.h"
#include "isocloud/runtime/engine.h"

namespace isocloud::render {

// A light in camera space: x to the right, y up, z towards the viewer.
struct Light {
  std::array<double, 3> direction;
  double intensity = 1;
};

struct Shading {
  Rgb front = parse_color("gold");
  Rgb back = parse_color("steelblue");  // where the normal faces away from the viewer
  Rgb singular = parse_color("crimson");  // points whose normal is undefined, drawn unlit
  Rgb cut = parse_color("grey");          // points on a clipping surface
  Rgb background = parse_color("white");
  double ambient = 0.22, diffuse = 0.78, specular = 0.3, shininess = 40;
  std::vector<Light> lights = {{{-0.4, 0.6, 0.7}, 0.85}, {{0.6, -0.2, 0.5}, 0.35}};
};

// The limits of a picture, the same for every front end.
inline constexpr int max_antialias = 64;  // jittered passes
inline constexpr int min_image_side = 16, max_image_side = 16384;

struct RenderOptions {
  ViewOptions view;
  int antialias = 1;  // jittered passes averaged
  Shading shading;
  double splat_scale = 1;  // splat side over the projected node diagonal
  int threads = 0;         // 0: all cores
};

// What is drawn of each point.
enum class Mark : std::uint8_t { Hidden, Shown, Cut };

struct Scene {
  const runtime::PointList& points;
  double node_size;  // the plotting nodes' largest side
  std::array<double, 3> box_lo, box_hi;  // the camera is fitted to this box
  std::vector<Mark> marks;               // per point; empty: all shown
  std::vector<float> field;              // per point, coloured by the diverging map; empty: front and back colours
  double field_range = 1;                // the field value drawn fully saturated
};

// The scene of a cloud as the engine made it: its box, and node size from its depth.
Scene scene_of(const runtime::PointCloud& cloud, const runtime::EngineOptions& engine);

Image render(const Scene& scene, const RenderOptions& options);

}  // namespace isocloud::render
