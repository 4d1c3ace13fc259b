// What the renderer's tests share: a cloud made by the engine, a unit box,
// coverage counts, the disc check of silhouettes, and how far a box reaches
// in a camera's image.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include <doctest/doctest.h>
#include <glm/vec3.hpp>

#include "isocloud/parser/parser.h"
#include "isocloud/render/renderer.h"
#include "isocloud/runtime/surface_compiler.h"

namespace isocloud::testing {

struct Cloud {
  ir::Graph graph;
  ir::NodeId root;
  runtime::EngineOptions options;
  runtime::PointCloud cloud;

  Cloud(const std::string& formula, double half, int depth) {
    root = parser::parse_formula(graph, parser::make_source("test", formula));
    options.box = {{-half, -half, -half}, {half, half, half}};
    options.depth = depth;
    cloud = runtime::generate(runtime::compile_surface(graph, root, runtime::ExclusionTest::MeanValue), options);
  }
  render::Drawing drawing() const { return render::drawing_of(cloud, options.box); }
};

inline const runtime::Box unit_box{{-1, -1, -1}, {1, 1, 1}};

// A side x side picture of the engine box seen along -x, orthographic: y to
// the right, z up, 0.94 * side / 2 pixels per unit in a unit box.
inline render::RenderOptions side_view(int side) {
  render::RenderOptions options;
  options.view.width = options.view.height = side;
  options.view.framing = render::Framing::Box;
  options.view.orthographic = true;
  options.view.azimuth = options.view.elevation = 0;
  return options;
}

inline bool covered(const render::Image& image, int x, int y) { return image.pixel(x, y)[3] > 0; }

inline std::size_t coverage(const render::Image& image) {
  std::size_t n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) n += covered(image, x, y);
  }
  return n;
}

// Checks that exactly the pixels within `radius` of the image centre are
// covered, to within `tolerance` pixels.
inline void check_disc(const render::Image& image, double radius, double tolerance) {
  int inside_missing = 0, outside_covered = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const double r = std::hypot(x + 0.5 - 0.5 * image.width, y + 0.5 - 0.5 * image.height);
      if (r < radius - tolerance && !covered(image, x, y)) ++inside_missing;
      if (r > radius + tolerance && covered(image, x, y)) ++outside_covered;
    }
  }
  CHECK(inside_missing == 0);
  CHECK(outside_covered == 0);
}

inline glm::dvec3 corner(const runtime::Box& box, int c) {
  return {(c & 1) != 0 ? box.hi[0] : box.lo[0], (c & 2) != 0 ? box.hi[1] : box.lo[1], (c & 4) != 0 ? box.hi[2] : box.lo[2]};
}

// How far the box's corners reach from the centre of the image's left
// `width` pixels, as a fraction of half of them, on the wider of the two axes.
inline double corner_reach(const render::Camera& camera, const runtime::Box& box, double width) {
  double reach = 0;
  for (int c = 0; c < 8; ++c) {
    const render::Projected p = camera.project(corner(box, c));
    reach = std::max({reach, std::abs(p.x - 0.5 * width) / (0.5 * width), std::abs(p.y - 0.5 * camera.height()) / (0.5 * camera.height())});
  }
  return reach;
}

inline runtime::CloudPoint point_at(float x, float y, float z, std::uint8_t depth) {
  return {{x, y, z}, {1, 0, 0}, runtime::SignChange, depth, runtime::ObjectKind::Surface, 0};
}

}  // namespace isocloud::testing
