// Contour lines (Section V) against analytic oracles: a sphere's latitude
// circle, a torus's parabolic circles, the two algorithms against each
// other, and the lines' width.
#include <cmath>
#include <numbers>
#include <vector>

#include <doctest/doctest.h>

#include "isocloud/codegen/evaluator.h"
#include "isocloud/scene/contour_nodes.h"
#include "isocloud/ir/curvature.h"
#include "isocloud/ir/derivative.h"
#include "support/render_fixtures.h"

using namespace isocloud;

namespace {

const render::Rgb blue{0, 0, 1};

// A cloud with contours of one field, rendered with the contour's blue
// channel alone: red surface, no specular light, so that a pixel's blue is
// the fraction of passes that drew a line there.
struct Contoured {
  testing::Cloud cloud;
  ir::NodeId g;
  std::shared_ptr<const codegen::Evaluator> evaluator;

  Contoured(const std::string& surface, double half, int depth, const std::string& field) : cloud(surface, half, depth) {
    ir::Differentiator d(cloud.graph);
    g = field == "gauss" ? ir::gaussian_curvature(d, cloud.root) : parser::parse_formula(cloud.graph, parser::make_source("g", field));
    evaluator = codegen::make_evaluator(cloud.graph, g, {.gradient = false, .interval = false, .mean_value = false}, codegen::Backend::Jit);
  }

  render::ContourLines lines(render::ContourSpace space, std::vector<double> levels, double width) {
    render::ContourLines l;
    l.label = "g";
    l.space = space;
    l.levels = std::move(levels);
    l.width = width;
    l.color = blue;
    const auto e = evaluator;
    l.field = [e](std::size_t n, const double* x, const double* y, const double* z, double* out) { e->batch(n, x, y, z, out); };
    if (space == render::ContourSpace::Object) {
      const runtime::SurfaceFunctions f = runtime::compile_surface(cloud.graph, cloud.root, runtime::ExclusionTest::MeanValue);
      l.nodes = scene::node_fields(cloud.cloud.points, {cloud.options.box, f.batch, l.field, 2});
    }
    return l;
  }

  render::Image render(const render::ViewOptions& view, render::ContourLines l, int passes = 1) const {
    render::RenderOptions options;
    options.view = view;
    options.antialias = passes;
    options.shading.front = options.shading.back = {1, 0, 0};
    options.shading.specular = 0;
    options.threads = 2;
    const std::vector<render::ContourLines> contours{std::move(l)};
    options.contours = contours;
    return render::render(cloud.drawing(), options);
  }
};

render::ViewOptions from_above(int side) {
  render::ViewOptions view;
  view.width = view.height = side;
  view.azimuth = 0;
  view.elevation = 90;
  view.orthographic = true;
  return view;
}

// The surface's pixels (the key at the lower left has no depth).
bool drawn(const render::Image& image, int x, int y) {
  return std::isfinite(image.depth[static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)]);
}
bool on_line(const render::Image& image, int x, int y) { return drawn(image, x, y) && image.pixel(x, y)[2] > 0.5F; }

struct Pixel {
  double x, y;
};

std::vector<Pixel> line_pixels(const render::Image& image) {
  std::vector<Pixel> pixels;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (on_line(image, x, y)) pixels.push_back({x + 0.5, y + 0.5});
    }
  }
  return pixels;
}

// The covered pixels' centroid and the radius of a disc of their area.
struct Disc {
  double x = 0, y = 0, radius = 0;
};

Disc silhouette(const render::Image& image) {
  Disc d;
  double n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (!drawn(image, x, y)) continue;
      d.x += x + 0.5, d.y += y + 0.5, ++n;
    }
  }
  d.x /= n, d.y /= n;
  d.radius = std::sqrt(n / std::numbers::pi);
  return d;
}

// Every pixel of `a` lies within `tolerance` pixels of one of `b`.
bool near_all(const std::vector<Pixel>& a, const std::vector<Pixel>& b, double tolerance) {
  for (const Pixel& p : a) {
    bool near = false;
    for (const Pixel& q : b) near = near || std::hypot(p.x - q.x, p.y - q.y) <= tolerance;
    if (!near) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("the contour z = 0.5 on a unit sphere seen from above is the circle of radius sqrt(3)/2, in both spaces") {
  Contoured sphere("x^2 + y^2 + z^2 - 1", 1.25, 7, "z");
  for (const render::ContourSpace space : {render::ContourSpace::Image, render::ContourSpace::Object}) {
    CAPTURE(static_cast<int>(space));
    render::RenderOptions options;
    options.view = from_above(300);
    const render::Image image = sphere.render(options.view, sphere.lines(space, {0.5}, 1.5));
    // The silhouette's centre and radius, from the camera (the splats reach past the silhouette).
    const render::Camera camera = render::camera_of(sphere.cloud.drawing(), options);
    const render::Projected centre = camera.project({0, 0, 0}), rim = camera.project({1, 0, 0});
    const Disc disc{centre.x, centre.y, std::hypot(rim.x - centre.x, rim.y - centre.y)};
    CHECK(std::abs(silhouette(image).radius - disc.radius) <= 3);
    const std::vector<Pixel> pixels = line_pixels(image);
    REQUIRE(pixels.size() > 100);
    std::vector<bool> degrees(360, false);
    double worst = 0;
    for (const Pixel& p : pixels) {
      const double dx = p.x - disc.x, dy = p.y - disc.y;
      worst = std::max(worst, std::abs(std::hypot(dx, dy) - std::sqrt(3.0) / 2 * disc.radius));
      const double angle = std::atan2(dy, dx) * 180 / std::numbers::pi + 180;
      degrees[static_cast<std::size_t>(std::min(359.0, std::floor(angle)))] = true;
    }
    CHECK(worst <= 1.5);
    CHECK(std::count(degrees.begin(), degrees.end(), false) == 0);
  }
}

TEST_CASE("image-space and object-space contours of x on a torus agree within 2 pixels") {
  Contoured torus("(sqrt(x^2 + y^2) - 1)^2 + z^2 - 0.16", 1.5, 7, "x");
  render::ViewOptions view;
  view.width = view.height = 300;
  view.azimuth = 30;
  view.elevation = 50;
  const std::vector<double> levels = {-1.1, -0.55, 0, 0.55, 1.1};
  const std::vector<Pixel> image_space = line_pixels(torus.render(view, torus.lines(render::ContourSpace::Image, levels, 1.5)));
  const std::vector<Pixel> object_space = line_pixels(torus.render(view, torus.lines(render::ContourSpace::Object, levels, 1.5)));
  REQUIRE(image_space.size() > 500);
  REQUIRE(object_space.size() > 500);
  CHECK(near_all(image_space, object_space, 2));
  CHECK(near_all(object_space, image_space, 2));
}

TEST_CASE("a contour line is as wide as asked, at any zoom and plot depth") {
  for (const int depth : {6, 8}) {
    Contoured sphere("x^2 + y^2 + z^2 - 1", 1.25, depth, "x");
    for (const int side : {240, 600}) {
      for (const double width : {1.5, 4.0}) {
        for (const render::ContourSpace space : {render::ContourSpace::Image, render::ContourSpace::Object}) {
          CAPTURE(depth);
          CAPTURE(side);
          CAPTURE(width);
          CAPTURE(static_cast<int>(space));
          const render::Image image = sphere.render(from_above(side), sphere.lines(space, {0}, width), 16);
          const Disc disc = silhouette(image);
          // Rows across the middle half of the sphere: the line x = 0 runs down the image there.
          double blue_sum = 0;
          int rows = 0;
          for (int y = static_cast<int>(disc.y - disc.radius / 2); y < static_cast<int>(disc.y + disc.radius / 2); ++y, ++rows) {
            for (int x = 0; x < image.width; ++x) blue_sum += image.pixel(x, y)[2];
          }
          CHECK(std::abs(blue_sum / rows - width) <= 0.75);
        }
      }
    }
  }
}

TEST_CASE("the contour points of Gaussian curvature 0 on a torus lie on its circles z = +-0.4, x^2 + y^2 = 1") {
  Contoured torus("(sqrt(x^2 + y^2) - 1)^2 + z^2 - 0.16", 1.5, 8, "gauss");
  const runtime::SurfaceFunctions f = runtime::compile_surface(torus.cloud.graph, torus.cloud.root, runtime::ExclusionTest::MeanValue);
  const auto e = torus.evaluator;
  const runtime::PointBatch g = [e](std::size_t n, const double* x, const double* y, const double* z, double* out) { e->batch(n, x, y, z, out); };
  const runtime::PointList points = scene::contour_points(torus.cloud.cloud.points, {torus.cloud.options.box, f.batch, g, 2}, {0}, 3);
  REQUIRE(points.size() > 500);
  const double diagonal = std::sqrt(3.0) * 3.0 / 256;
  std::vector<bool> upper(360, false), lower(360, false);
  double worst = 0;
  for (const runtime::CloudPoint& p : points) {
    CHECK(p.kind == runtime::ObjectKind::Contour);
    CHECK(p.object == 3);
    const double rho = std::hypot(p.position[0], p.position[1]);
    worst = std::max(worst, std::hypot(rho - 1, std::abs(p.position[2]) - 0.4));
    const double angle = std::atan2(p.position[1], p.position[0]) * 180 / std::numbers::pi + 180;
    (p.position[2] > 0 ? upper : lower)[static_cast<std::size_t>(std::min(359.0, std::floor(angle)))] = true;
  }
  CHECK(worst <= diagonal);
  CHECK(std::count(upper.begin(), upper.end(), false) == 0);
  CHECK(std::count(lower.begin(), lower.end(), false) == 0);
}
