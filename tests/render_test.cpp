// The renderer on real images: silhouettes against analytic answers, the
// z-buffer, rays, clipping and the written file.
#include <doctest/doctest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <OpenImageIO/imageio.h>
#include <glm/geometric.hpp>

#include "isocloud/parser/parser.h"
#include "isocloud/render/point_fields.h"
#include "isocloud/render/renderer.h"
#include "isocloud/runtime/surface_compiler.h"

using namespace isocloud;

namespace {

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
  render::Scene scene() const { return render::scene_of(cloud, options); }
};

bool covered(const render::Image& image, int x, int y) { return image.pixel(x, y)[3] > 0; }

// Checks that exactly the pixels within `radius` of the image centre are
// covered, to within two pixels.
void check_disc(const render::Image& image, double radius) {
  int inside_missing = 0, outside_covered = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const double r = std::hypot(x + 0.5 - 0.5 * image.width, y + 0.5 - 0.5 * image.height);
      if (r < radius - 2 && !covered(image, x, y)) ++inside_missing;
      if (r > radius + 2 && covered(image, x, y)) ++outside_covered;
    }
  }
  CHECK(inside_missing == 0);
  CHECK(outside_covered == 0);
}

}  // namespace

TEST_CASE("a sphere's silhouette has its analytic radius, with no background inside it") {
  const double r = 0.8;
  const Cloud sphere("x^2 + y^2 + z^2 - 0.64", 1.0, 8);
  for (bool orthographic : {true, false}) {
    for (double azimuth : {0.0, 37.0, 120.0}) {
      render::RenderOptions options;
      options.view.width = options.view.height = 400;
      options.view.orthographic = orthographic;
      options.view.azimuth = azimuth;
      options.view.elevation = azimuth / 3;
      const render::Scene scene = sphere.scene();
      const render::Image image = render::render(scene, options);
      // The silhouette of a sphere at distance d: radius f r / sqrt(d^2 - r^2) in perspective.
      const render::Camera camera(scene.box_lo, scene.box_hi, options.view);
      const double d = glm::length(camera.eye()), f = camera.pixels_per_unit(1);
      const double radius = orthographic ? r * f : f * r / std::sqrt(d * d - r * r);
      CAPTURE(orthographic);
      CAPTURE(azimuth);
      check_disc(image, radius);
    }
  }
}

TEST_CASE("the z-buffer keeps the nearest point, whatever the order") {
  runtime::PointList points(2);
  // Two points on the line of sight through the centre, seen from +x: the
  // nearer faces the viewer (front colour), the farther faces away.
  points[0] = {{0.5F, 0, 0}, {1, 0, 0}, runtime::SignChange, 9, runtime::ObjectKind::Surface, 0};
  points[1] = {{-0.5F, 0, 0}, {1, 0, 0}, runtime::SignChange, 9, runtime::ObjectKind::Surface, 0};
  for (int order = 0; order < 2; ++order) {
    if (order == 1) std::swap(points[0], points[1]);
    render::Scene scene{points, 0.1, {-1, -1, -1}, {1, 1, 1}, {}, {}, 1};
    render::RenderOptions options;
    options.view.width = options.view.height = 64;
    options.view.azimuth = options.view.elevation = 0;
    options.shading.front = {1, 0, 0};
    options.shading.back = {0, 0, 1};
    const render::Image image = render::render(scene, options);
    const float* centre = image.pixel(32, 32);
    CHECK(centre[3] == 1);
    CHECK(centre[0] > 0.5F);
    CHECK(centre[2] == doctest::Approx(0).epsilon(0.01));
    const render::Camera camera(scene.box_lo, scene.box_hi, options.view);
    CHECK(image.depth[32 * 64 + 32] == doctest::Approx(glm::length(camera.eye()) - 0.5).epsilon(1e-5));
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
  const render::Scene scene = steiner.scene();
  const render::Image image = render::render(scene, options);
  const render::Camera camera(scene.box_lo, scene.box_hi, options.view);
  // The body (|x|, |y|, |z| <= 1/2) projects within this many pixels of the centre.
  const double body = camera.pixels_per_unit(1) * 0.5 * std::sqrt(3.0) + 4;
  const auto clear_of_body = [&](double x, double y) { return std::hypot(x - 300, y - 300) > body; };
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
  render::Clipping clipping;
  clipping.surface = parser::parse_formula(sphere.graph, parser::make_source("clip", "x + y + z"));
  const double band = 2.0 / 128;
  const std::vector<render::Mark> marks = render::clip_marks(sphere.graph, clipping, sphere.cloud.points, band);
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

TEST_CASE("an image written as PNG and EXR reads back with its size and channels") {
  const Cloud sphere("x^2 + y^2 + z^2 - 0.64", 1.0, 6);
  render::RenderOptions options;
  options.view.width = 120;
  options.view.height = 80;
  options.antialias = 4;
  const render::Image image = render::render(sphere.scene(), options);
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
