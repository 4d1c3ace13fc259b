// Ray casting through the Session: the same picture as the point renderer
// where the surface is a surface, with the same clipping, colours and contours.
#include <algorithm>
#include <cmath>

#include <doctest/doctest.h>

#include "isocloud/scene/session.h"
#include "support/library.h"

using namespace isocloud;

namespace {

scene::Scene named(const std::string& name) { return scene::scene_of({{"formula", name}, {}}); }

scene::View view_of(scene::Renderer renderer, int side = 300) {
  scene::View v;
  v.width = v.height = side;
  v.framing = render::Framing::Box;
  v.renderer = renderer;
  v.singular = render::Rgb{0, 1, 0};  // a colour no lit pixel has
  return v;
}

bool covered(const render::Image& image, int x, int y) { return image.pixel(x, y)[3] > 0; }

bool singular_colour(const render::Image& image, int x, int y) {
  const float* p = image.pixel(x, y);
  return p[0] == 0 && p[1] == 1 && p[2] == 0;
}

struct Agreement {
  std::size_t both = 0, either = 0;
  double share() const { return either == 0 ? 1 : static_cast<double>(both) / static_cast<double>(either); }
};

// Pixels covered by both images over those covered by either, leaving out
// the point image's singular pixels (1-D features: ray casting cannot see them).
Agreement agreement(const render::Image& points, const render::Image& rays) {
  Agreement a;
  for (int y = 0; y < points.height; ++y) {
    for (int x = 0; x < points.width; ++x) {
      if (singular_colour(points, x, y)) continue;
      const bool p = covered(points, x, y), r = covered(rays, x, y);
      a.both += p && r;
      a.either += p || r;
    }
  }
  return a;
}

render::Image copy(const render::Image& image) { return image; }

// The middle of the first run of covered pixels on the middle row (a
// legend, drawn to its right, moves the surface left).
int sphere_column(const render::Image& image) {
  const int y = image.height / 2;
  int lo = 0;
  while (lo < image.width && !covered(image, lo, y)) ++lo;
  int hi = lo;
  while (hi < image.width && covered(image, hi, y)) ++hi;
  return (lo + hi) / 2;
}

}  // namespace

TEST_CASE("ray casting and point splatting agree on the foreground of a torus and of Steiner's surface") {
  scene::Session session(testing::source_library(), 2);
  scene::Run run;
  run.depth = 9;
  for (const char* name : {"torus", "steiner"}) {
    CAPTURE(std::string(name));
    const render::Image points = copy(session.image(named(name), run, view_of(scene::Renderer::Points, 600)).image);
    const scene::ImageResult rays = session.image(named(name), run, view_of(scene::Renderer::Raycast, 600));
    REQUIRE(rays.rays);
    CHECK(rays.rays->hits > 10000);
    const Agreement a = agreement(points, rays.image);
    CHECK(a.either > 10000);
    CHECK(a.share() >= 0.98);
  }
}

TEST_CASE("a ray-cast clip shows what lies behind the removed part, as the point renderer does") {
  scene::Session session(testing::source_library(), 2);
  scene::Scene sphere = named("sphere");
  sphere.clip = scene::Expression{"--clip", "y"};  // keeps y <= 0
  scene::Run run;
  run.depth = 8;
  scene::View v = view_of(scene::Renderer::Points);
  v.direction = std::array<double, 2>{90, 0};  // the eye on the y axis, looking at the cut
  const render::Image points = copy(session.image(sphere, run, v).image);
  v.renderer = scene::Renderer::Raycast;
  const render::Image rays = copy(session.image(sphere, run, v).image);
  CHECK(agreement(points, rays).share() >= 0.97);
  // At the centre the eye looks into the kept half: its inside, the back colour.
  const float* centre = rays.pixel(150, 150);
  const render::Rgb back = v.back;
  CHECK(centre[2] > centre[0]);
  CHECK(back.b > back.r);
}

TEST_CASE("a ray-cast colour field and contours follow the field") {
  scene::Session session(testing::source_library(), 2);
  scene::Scene sphere = named("sphere");
  sphere.color_by = scene::Expression{"--color-by", "z"};
  scene::Run run;
  run.depth = 7;
  scene::View v = view_of(scene::Renderer::Raycast);
  v.direction = std::array<double, 2>{0, 0};
  const render::Image image = copy(session.image(sphere, run, v).image);
  // z > 0 above the sphere's centre, z < 0 below: the diverging map's two ends.
  const int column = sphere_column(image);
  int first = image.height, last = -1;
  for (int y = 0; y < image.height; ++y) {
    if (covered(image, column, y)) {
      first = std::min(first, y);
      last = std::max(last, y);
    }
  }
  REQUIRE(last - first > 100);
  const float* top = image.pixel(column, first + 20);
  const float* bottom = image.pixel(column, last - 20);
  CHECK(top[0] > top[2]);
  CHECK(bottom[2] > bottom[0]);

  scene::Scene lined = named("sphere");
  lined.contours.push_back({scene::Expression{"--contour", "z"}, {0.0}, {}, render::ContourSpace::Image, 3, render::Rgb{1, 0, 0}});
  const render::Image contours = copy(session.image(lined, run, v).image);
  // The level z = 0 crosses the picture's middle row.
  int red = 0;
  for (int x = 0; x < contours.width; ++x) {
    const float* p = contours.pixel(x, 150);
    red += p[0] == 1 && p[1] == 0 && p[2] == 0;
  }
  CHECK(red > 100);
}

TEST_CASE("a ray-cast image keeps its coarse cloud apart: the points' kept cloud is reused after it") {
  scene::Session session(testing::source_library(), 2);
  scene::Run run;
  run.depth = 8;
  const scene::ImageResult first = session.image(named("torus"), run, view_of(scene::Renderer::Points, 100));
  CHECK_FALSE(first.cloud_reused);
  const std::size_t points = first.cloud.points.size();
  const scene::ImageResult rays = session.image(named("torus"), run, view_of(scene::Renderer::Raycast, 100));
  CHECK(rays.cloud.points.size() < points);  // the coarse cloud, depth 7
  REQUIRE(session.kept_cloud());
  CHECK(session.kept_cloud()->cloud.points.size() == points);
  scene::View other = view_of(scene::Renderer::Points, 100);
  other.direction = std::array<double, 2>{10, 10};
  CHECK(session.image(named("torus"), run, other).cloud_reused);
}

TEST_CASE("ray casting refuses what it cannot draw") {
  scene::Session session(testing::source_library(), 2);
  scene::Scene s = named("sphere");
  s.surfaces.push_back({{"--intersect", "z"}, {}});
  s.curves.push_back({0, 1});
  CHECK_THROWS_WITH_AS(session.image(s, {}, view_of(scene::Renderer::Raycast)), doctest::Contains("--renderer points"), std::invalid_argument);
  scene::View v = view_of(scene::Renderer::Raycast);
  v.eps = 0;
  CHECK_THROWS_AS(session.image(named("sphere"), {}, v), std::invalid_argument);
}
