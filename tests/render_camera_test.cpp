// The camera: rays through pixels against its projection, and what it frames
// (the shown points, or the engine box) against the image's margins.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>

#include <glm/geometric.hpp>

#include "isocloud/render/renderer.h"
#include "isocloud/render/splatting.h"
#include "support/render_fixtures.h"

using namespace isocloud;
using namespace isocloud::testing;

TEST_CASE("a ray through a pixel position projects back to it, perspective and orthographic") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0, 1);
  for (bool orthographic : {true, false}) {
    for (int v = 0; v < 3; ++v) {
      render::ViewOptions view;
      view.width = 320;
      view.height = 200;
      view.orthographic = orthographic;
      view.azimuth = 70.0 * v - 40;
      view.elevation = 35.0 * v - 30;
      if (v == 2) view.look_from = std::array<double, 3>{3, -2, 1.5};
      const render::Camera camera = render::Camera(unit_box, view).jittered(0.3, -0.2);
      for (int k = 0; k < 20; ++k) {
        const double px = 320 * unit(rng), py = 200 * unit(rng);
        const render::Ray ray = camera.ray(px, py);
        CHECK(glm::length(ray.direction) == doctest::Approx(1).epsilon(1e-12));
        if (orthographic) CHECK(glm::length(ray.direction - camera.forward()) < 1e-12);
        if (!orthographic) CHECK(glm::length(ray.origin - camera.eye()) < 1e-12);
        double last_depth = 0;
        for (double t : {0.5, 2.0, 7.0}) {
          const render::Projected p = camera.project(ray.origin + t * ray.direction);
          CAPTURE(orthographic);
          CAPTURE(v);
          CHECK(p.x == doctest::Approx(px).epsilon(1e-9));
          CHECK(p.y == doctest::Approx(py).epsilon(1e-9));
          CHECK(p.depth > last_depth);
          last_depth = p.depth;
        }
      }
    }
  }
}

TEST_CASE("point framing: the shown points' box fills the image to the margin and nothing is cut off") {
  // A sphere of radius 0.5 in a loose box, and Steiner's surface whose rays reach the box's faces.
  const Cloud sphere("x^2 + y^2 + z^2 - 0.25", 1.5, 6);
  const Cloud steiner("x^2 y^2 + y^2 z^2 + z^2 x^2 - x y z", 2.0, 6);
  for (const Cloud* cloud : {&sphere, &steiner}) {
    const render::Drawing drawing = cloud->drawing();
    const runtime::Box framed = render::framed_box(drawing, render::Framing::Points);
    // The box of the points' nodes: it holds each, and each face touches one.
    for (std::size_t k = 0; k < 3; ++k) {
      double lo = 1e9, hi = -1e9;
      for (std::size_t i = 0; i < drawing.points.size(); ++i) {
        lo = std::min(lo, drawing.points[i].position[k] - 0.5 * drawing.node_side(i));
        hi = std::max(hi, drawing.points[i].position[k] + 0.5 * drawing.node_side(i));
      }
      CHECK(framed.lo[k] == doctest::Approx(lo).epsilon(1e-12));
      CHECK(framed.hi[k] == doctest::Approx(hi).epsilon(1e-12));
    }
    for (bool orthographic : {true, false}) {
      for (const auto& [azimuth, elevation] : {std::pair{30.0, 20.0}, std::pair{100.0, -40.0}, std::pair{0.0, 0.0}, std::pair{200.0, 75.0}}) {
        render::RenderOptions options;
        options.view.width = 240;
        options.view.height = 160;
        options.view.orthographic = orthographic;
        options.view.azimuth = azimuth;
        options.view.elevation = elevation;
        const render::Camera camera = render::camera_of(drawing, options);
        CAPTURE(cloud == &sphere);
        CAPTURE(orthographic);
        CAPTURE(azimuth);
        CHECK(corner_reach(camera, framed, camera.width()) == doctest::Approx(0.94).epsilon(1e-9));
        const render::Image image = render::render(drawing, options);
        int border = 0;
        for (int x = 0; x < image.width; ++x) border += covered(image, x, 0) + covered(image, x, image.height - 1);
        for (int y = 0; y < image.height; ++y) border += covered(image, 0, y) + covered(image, image.width - 1, y);
        CHECK(border == 0);
        options.view.framing = render::Framing::Box;
        if (cloud == &sphere) CHECK(coverage(image) > 4 * coverage(render::render(drawing, options)));
      }
    }
  }
}

TEST_CASE("point framing includes lone points and hidden points are not framed, and nothing shown frames the box") {
  runtime::PointList points = {point_at(0.1F, 0.2F, 0.3F, 6), point_at(0.7F, -0.8F, 0.9F, 6)};
  points[1].flags = runtime::Quandary | runtime::Singular;
  render::Drawing drawing{points, 4, {{-2, -2, -2}, {2, 2, 2}}, {}, {}, 1};
  const double half = 0.5 * std::ldexp(4.0, -6);
  runtime::Box framed = render::framed_box(drawing, render::Framing::Points);
  CHECK(framed.lo[0] == doctest::Approx(0.1 - half));
  CHECK(framed.hi[0] == doctest::Approx(0.7 + half));
  CHECK(framed.lo[1] == doctest::Approx(-0.8 - half));
  CHECK(framed.hi[2] == doctest::Approx(0.9 + half));
  drawing.marks = {render::Mark::Shown, render::Mark::Hidden};
  framed = render::framed_box(drawing, render::Framing::Points);
  CHECK(framed.hi[0] == doctest::Approx(0.1 + half));
  CHECK(framed.lo[0] == doctest::Approx(0.1 - half));
  drawing.marks = {render::Mark::Hidden, render::Mark::Hidden};
  framed = render::framed_box(drawing, render::Framing::Points);
  CHECK(framed.lo == drawing.box.lo);
  CHECK(framed.hi == drawing.box.hi);
  const runtime::PointList none;
  framed = render::framed_box({none, 4, drawing.box, {}, {}, 1}, render::Framing::Points);
  CHECK(framed.hi == drawing.box.hi);
}

TEST_CASE("Framing::Box frames the engine box as before, wherever the points are") {
  const runtime::PointList points = {point_at(0.9F, 0.9F, 0.9F, 5)};
  const render::Drawing drawing{points, 2, unit_box, {}, {}, 1};
  render::RenderOptions options = side_view(200);
  render::ViewOptions& view = options.view;
  // Seen along -x the cube's half-width is 1; from 45 degrees, sqrt(2).
  CHECK(render::camera_of(drawing, options).pixels_per_unit(1) == doctest::Approx(0.94 * 100));
  view.azimuth = 45;
  CHECK(render::camera_of(drawing, options).pixels_per_unit(1) == doctest::Approx(0.94 * 100 / std::sqrt(2.0)));
  // In perspective the eye stands where the cube's bounding sphere fills the field of view.
  view.orthographic = false;
  view.elevation = 20;
  const render::Camera camera = render::camera_of(drawing, options);
  CHECK(glm::length(camera.eye()) == doctest::Approx(std::sqrt(3.0) / std::sin(15 * std::numbers::pi / 180)));
  CHECK(corner_reach(camera, unit_box, camera.width()) == doctest::Approx(0.94).epsilon(1e-9));
  CHECK(glm::length(camera.forward() + glm::normalize(camera.eye())) < 1e-12);
  CHECK(render::parse_framing("box") == render::Framing::Box);
  CHECK(render::parse_framing("points") == render::Framing::Points);
  CHECK_THROWS_WITH_AS(render::parse_framing("tight"), doctest::Contains("points or box"), std::invalid_argument);
}
