// The renderer on real images: silhouettes against analytic answers, the
// frame buffer against a brute-force oracle, splat sizes, curves, clipping,
// the legend and the written file. Camera rays and framing are in
// render_camera_test.cpp.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include <OpenImageIO/imageio.h>
#include <glm/geometric.hpp>

#include "isocloud/parser/parser.h"
#include "isocloud/render/renderer.h"
#include "isocloud/render/splatting.h"
#include "isocloud/runtime/surface_compiler.h"
#include "isocloud/scene/point_fields.h"
#include "support/render_fixtures.h"

using namespace isocloud;
using namespace isocloud::testing;

TEST_CASE("a sphere's silhouette has its analytic radius, with no background inside it") {
  const double r = 0.8;
  const Cloud sphere("x^2 + y^2 + z^2 - 0.64", 1.0, 8);
  const render::Drawing drawing = sphere.drawing();
  for (render::Framing framing : {render::Framing::Points, render::Framing::Box}) {
    for (bool orthographic : {true, false}) {
      for (double azimuth : {0.0, 37.0, 120.0}) {
        render::RenderOptions options;
        options.view.width = options.view.height = 400;
        options.view.orthographic = orthographic;
        options.view.azimuth = azimuth;
        options.view.elevation = azimuth / 3;
        options.view.framing = framing;
        const render::Image image = render::render(drawing, options);
        // The silhouette of a sphere at distance d: radius f r / sqrt(d^2 - r^2) in perspective.
        const render::Camera camera = render::camera_of(drawing, options);
        const double d = glm::length(camera.eye()), f = camera.pixels_per_unit(1);
        const double radius = orthographic ? r * f : f * r / std::sqrt(d * d - r * r);
        // Two pixels, or more where the splats (half a splat beyond the
        // silhouette, the nearest the largest) and pixel centres need it.
        const double splat = std::ldexp(2.0, -8) * std::sqrt(3.0) * camera.pixels_per_unit(orthographic ? 1 : d - r);
        const double tolerance = std::max(2.0, 0.5 * splat + 0.75);
        CAPTURE(framing == render::Framing::Points);
        CAPTURE(orthographic);
        CAPTURE(azimuth);
        check_disc(image, radius, tolerance);
      }
    }
  }
}

TEST_CASE("the z-buffer keeps the nearest point, whatever the order") {
  runtime::PointList points(2);
  // Two points on the line of sight through the centre, seen from +x: the
  // nearer faces the viewer (front colour), the farther faces away.
  points[0] = point_at(0.5F, 0, 0, 4);
  points[1] = point_at(-0.5F, 0, 0, 4);
  for (int order = 0; order < 2; ++order) {
    if (order == 1) std::swap(points[0], points[1]);
    const render::Drawing drawing{points, 2, unit_box, {}, {}, 1};
    render::RenderOptions options;
    options.view.width = options.view.height = 64;
    options.view.azimuth = options.view.elevation = 0;
    options.shading.front = {1, 0, 0};
    options.shading.back = {0, 0, 1};
    const render::Image image = render::render(drawing, options);
    const float* centre = image.pixel(32, 32);
    CHECK(centre[3] == 1);
    CHECK(centre[0] > 0.5F);
    CHECK(centre[2] == doctest::Approx(0).epsilon(0.01));
    const render::Camera camera = render::camera_of(drawing, options);
    CHECK(image.depth[32 * 64 + 32] == doctest::Approx(camera.eye().x - 0.5).epsilon(1e-5));
  }
}

TEST_CASE("the frame buffer holds, at each pixel, the nearest covering point, by a brute-force oracle") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coordinate(-1, 1);
  runtime::PointList points(300);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const glm::vec3 n = glm::normalize(glm::vec3(coordinate(rng), coordinate(rng), coordinate(rng)));
    points[i] = {{coordinate(rng), coordinate(rng), coordinate(rng)}, {n.x, n.y, n.z},
                 static_cast<std::uint8_t>(1 + rng() % 7), static_cast<std::uint8_t>(2 + rng() % 3),
                 static_cast<runtime::ObjectKind>(rng() % 3), static_cast<std::uint8_t>(rng() % 5)};
  }
  const render::Drawing drawing{points, 2, unit_box, {}, {}, 1};
  for (bool orthographic : {true, false}) {
    render::RenderOptions options;
    render::ViewOptions& view = options.view;
    view.width = 96;
    view.height = 72;
    view.orthographic = orthographic;
    const render::Camera camera = render::camera_of(drawing, options);
    render::FrameBuffer frame;
    render::splat(drawing, camera, 1, frame);
    REQUIRE(frame.width == 96);
    REQUIRE(frame.height == 72);
    // Each point's square: its projection and half its side.
    std::vector<std::pair<render::Projected, double>> squares;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const render::Projected p = camera.project({points[i].position[0], points[i].position[1], points[i].position[2]});
      squares.emplace_back(p, 0.5 * drawing.node_side(i) * std::sqrt(3.0) * camera.pixels_per_unit(p.depth));
    }
    // So that each square holds a pixel centre on each axis.
    REQUIRE(std::min_element(squares.begin(), squares.end(), [](auto& a, auto& b) { return a.second < b.second; })->second >= 0.5);
    int wrong = 0, drawn = 0, checked = 0;
    for (int y = 0; y < frame.height; ++y) {
      for (int x = 0; x < frame.width; ++x) {
        // The nearest point whose square holds the pixel's centre; a pixel
        // centre within a hair of a square's edge is left out.
        std::size_t nearest = render::FrameBuffer::no_source;
        float nearest_depth = 0;
        bool edge = false;
        for (std::size_t i = 0; i < points.size(); ++i) {
          const auto& [p, half] = squares[i];
          const double dx = std::abs(x + 0.5 - p.x), dy = std::abs(y + 0.5 - p.y);
          edge = edge || (std::abs(dx - half) < 1e-6 && dy < half + 1e-6) || (std::abs(dy - half) < 1e-6 && dx < half + 1e-6);
          // Curves are drawn a node diagonal nearer (splatting.h).
          const double bias = points[i].kind == runtime::ObjectKind::Curve ? drawing.node_side(i) * std::sqrt(3.0) : 0;
          const auto depth = static_cast<float>(std::max(p.depth - bias, 0.5 * p.depth));
          if (dx < half && dy < half && (nearest == render::FrameBuffer::no_source || depth < nearest_depth)) {
            nearest = i;
            nearest_depth = depth;
          }
        }
        if (edge) continue;
        ++checked;
        const std::size_t at = frame.index(x, y);
        if (nearest == render::FrameBuffer::no_source) {
          wrong += !(frame.empty_at(at) && std::isinf(frame.depth(at)));
          continue;
        }
        ++drawn;
        wrong += !(frame.source(at) == nearest && frame.depth(at) == nearest_depth);
      }
    }
    CAPTURE(orthographic);
    CHECK(wrong == 0);
    CHECK(checked > 96 * 72 * 9 / 10);
    CHECK(drawn > 1000);
    CHECK(checked - drawn > 100);
  }
}

TEST_CASE("a cloud mixing depths sizes each splat by its own node") {
  // Seen along -x, orthographic: y to the right, z up, 94 pixels per unit.
  const runtime::PointList points = {point_at(0, -0.5F, 0, 3), point_at(0, 0.5F, 0, 5)};
  const render::Drawing drawing{points, 2, unit_box, {}, {}, 1};
  const render::RenderOptions options = side_view(200);
  const render::Camera camera = render::camera_of(drawing, options);
  render::FrameBuffer frame;
  render::splat(drawing, camera, 1, frame);
  for (std::uint32_t i = 0; i < 2; ++i) {
    int lo_x = frame.width, hi_x = -1, lo_y = frame.height, hi_y = -1, count = 0;
    for (int y = 0; y < frame.height; ++y) {
      for (int x = 0; x < frame.width; ++x) {
        if (frame.source(frame.index(x, y)) != i) continue;
        ++count;
        lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x), lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
      }
    }
    const double side = std::ldexp(2.0, -points[i].depth) * std::sqrt(3.0) * camera.pixels_per_unit(1);
    CAPTURE(i);
    CHECK(std::abs(hi_x - lo_x + 1 - side) <= 1);
    CHECK(std::abs(hi_y - lo_y + 1 - side) <= 1);
    CHECK(count == (hi_x - lo_x + 1) * (hi_y - lo_y + 1));  // a full square
  }
}

TEST_CASE("Steiner's three rays are thin lines of lit pixels along their projected axes") {
  // A box twice the body's size and more, so that the rays reach well
  // beyond the body's projection.
  const Cloud steiner("x^2 y^2 + y^2 z^2 + z^2 x^2 - x y z", 2.0, 8);
  render::RenderOptions options;
  options.view.width = options.view.height = 600;
  options.view.orthographic = true;
  options.view.azimuth = 30;
  options.view.elevation = 25;
  const render::Drawing drawing = steiner.drawing();
  const render::Image image = render::render(drawing, options);
  const render::Camera camera = render::camera_of(drawing, options);
  const render::Projected centre = camera.project(glm::dvec3(0));
  // The body (|x|, |y|, |z| <= 1/2) projects within this many pixels of the origin.
  const double body = camera.pixels_per_unit(1) * 0.5 * std::sqrt(3.0) + 4;
  const auto clear_of_body = [&](double x, double y) { return std::hypot(x - centre.x, y - centre.y) > body; };
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      glm::dvec3 along(0);
      along[axis] = sign;
      const render::Projected a = camera.project(0.6 * along), b = camera.project(1.9 * along);
      // The projected axis, and a unit normal to it in the image.
      const double dx = b.x - a.x, dy = b.y - a.y, length = std::hypot(dx, dy);
      const double nx = -dy / length, ny = dx / length;
      int lit = 0, samples = 0, wide = 0, beside = 0;
      for (double t = 0; t <= 1; t += 0.01) {
        const double x = a.x + t * dx, y = a.y + t * dy;
        ++samples;
        bool near = false;
        for (int o = -1; o <= 1; ++o) near = near || covered(image, static_cast<int>(x + o * nx), static_cast<int>(y + o * ny));
        lit += near;
        for (double side : {-6.0, 6.0}) {
          const double px = x + side * nx, py = y + side * ny;
          if (!clear_of_body(px, py)) continue;
          ++beside;
          wide += covered(image, static_cast<int>(px), static_cast<int>(py));
        }
      }
      CAPTURE(axis);
      CAPTURE(sign);
      CHECK(lit == samples);
      CHECK(beside > 50);
      CHECK(wide == 0);
    }
  }
}

TEST_CASE("a clip plane removes exactly the points on its positive side, and marks the cut") {
  Cloud sphere("x^2 + y^2 + z^2 - 0.64", 1.0, 7);
  scene::Clipping clipping;
  clipping.surface = parser::parse_formula(sphere.graph, parser::make_source("clip", "x + y + z"));
  const double band = 2.0 / 128;
  const std::vector<render::Mark> marks = scene::clip_marks(sphere.graph, clipping, sphere.cloud.points, band, codegen::Backend::Jit);
  REQUIRE(marks.size() == sphere.cloud.points.size());
  int cut = 0;
  for (std::size_t i = 0; i < marks.size(); ++i) {
    const auto& p = sphere.cloud.points[i].position;
    const double c = static_cast<double>(p[0]) + p[1] + p[2];
    CHECK((marks[i] == render::Mark::Hidden) == (c > 0));
    if (marks[i] == render::Mark::Cut) {
      ++cut;
      CHECK(-c / std::sqrt(3.0) <= band * 1.0001);
    }
  }
  CHECK(cut > 0);
}

TEST_CASE("the legend is drawn over the averaged passes, fully opaque, beside the picture") {
  const Cloud sphere("x^2 + y^2 + z^2 - 0.64", 1.0, 5);
  render::RenderOptions options;
  options.view.width = options.view.height = 240;
  options.antialias = 4;
  options.legend = render::Legend{2.5, "gauss"};
  const render::Image image = render::render(sphere.drawing(), options);
  // The bar's column (unit = 240 / 60 pixels): top red, middle white, bottom blue.
  const int x = 240 - 6 * 4;
  const float* top = image.pixel(x, 240 / 5);
  const float* middle = image.pixel(x, 120);
  const float* bottom = image.pixel(x, 239 - 240 / 5);
  CHECK(top[3] == 1);
  CHECK(bottom[3] == 1);
  CHECK(top[0] > 2 * top[2]);
  CHECK(bottom[2] > 2 * bottom[0]);
  CHECK(middle[1] > 0.9F);
  // The picture is framed left of the legend.
  const int margin = render::legend_margin(240, 240, *options.legend);
  CHECK(margin >= 7 * 4);
  const render::Drawing drawing = sphere.drawing();
  const render::Camera camera = render::camera_of(drawing, options);
  double right = 0;
  for (const runtime::CloudPoint& p : drawing.points) right = std::max(right, camera.project({p.position[0], p.position[1], p.position[2]}).x);
  CHECK(right < 240 - margin);
  // The framed box's corners fill what is left of the image.
  const runtime::Box framed = render::framed_box(drawing, options.view.framing);
  CHECK(corner_reach(camera, framed, 240 - margin) == doctest::Approx(0.94).epsilon(1e-9));
}

TEST_CASE("an image written as PNG and EXR reads back with its size and channels") {
  const Cloud sphere("x^2 + y^2 + z^2 - 0.64", 1.0, 6);
  render::RenderOptions options;
  options.view.width = 120;
  options.view.height = 80;
  options.antialias = 4;
  const render::Image image = render::render(sphere.drawing(), options);
  for (float v : image.rgba) REQUIRE(std::isfinite(v));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("isocloud-render-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  for (const char* name : {"image.png", "image.exr"}) {
    const std::filesystem::path path = dir / name;
    render::write_image(image, path);
    auto in = OIIO::ImageInput::open(path.string());
    REQUIRE(in);
    const OIIO::ImageSpec& spec = in->spec();
    CHECK(spec.width == 120);
    CHECK(spec.height == 80);
    const bool exr = path.extension() == ".exr";
    CHECK(spec.nchannels == (exr ? 5 : 3));
    std::vector<float> pixels(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
    REQUIRE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
    // EXR keeps the premultiplied colour and coverage; PNG has the colour over the background.
    for (const auto& [x, y] : {std::pair{60, 40}, std::pair{2, 2}, std::pair{60, 12}}) {
      const float* px = image.pixel(x, y);
      const std::size_t at = (static_cast<std::size_t>(y) * 120 + x) * static_cast<std::size_t>(spec.nchannels);
      CAPTURE(x);
      CAPTURE(y);
      if (exr) {
        CHECK(pixels[at] == doctest::Approx(px[0]));
        CHECK(pixels[at + 3] == doctest::Approx(px[3]));
      } else {
        CHECK(pixels[at] == doctest::Approx(px[0] + (1 - px[3]) * image.background.r).epsilon(0.5 / 255));
      }
    }
  }
  CHECK_THROWS_WITH_AS(render::write_image(image, dir / "no-such-folder" / "x.png"), doctest::Contains("no such folder"), std::runtime_error);
  CHECK_THROWS_WITH_AS(render::write_image(image, dir / "x.unknown-format"), doctest::Contains("no image format"), std::runtime_error);
  std::size_t left = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) left += entry.path().filename().string().starts_with(".");
  CHECK(left == 0);  // no temporary left behind
  std::filesystem::remove_all(dir);
}

TEST_CASE("a curve point draws over the surface it lies on, unlit in the curve colour") {
  // A surface point just in front of a curve point on the same line of sight
  // (seen along -x, orthographic): without the curve's bias it would hide it.
  runtime::PointList points = {point_at(0.01F, 0, 0, 5), point_at(0, 0, 0, 5)};
  points[1].kind = runtime::ObjectKind::Curve;
  const render::Drawing drawing{points, 2, unit_box, {}, {}, 1};
  render::RenderOptions options = side_view(64);
  options.shading.curve = render::parse_color("#0000ff");
  const render::Image image = render::render(drawing, options);
  const float* centre = image.pixel(32, 32);
  CHECK(centre[0] == doctest::Approx(0));
  CHECK(centre[2] == doctest::Approx(1));
  points[1].kind = runtime::ObjectKind::Surface;
  const float* hidden = render::render(drawing, options).pixel(32, 32);
  CHECK(hidden[0] > 0.5F);  // the gold surface point wins without the curve
}
