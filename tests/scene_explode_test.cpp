// The session's exploded views and shown surfaces: what is drawn moves,
// what is kept does not.
#include <algorithm>
#include <cmath>

#include <doctest/doctest.h>

#include "isocloud/scene/session.h"
#include "support/library.h"

using namespace isocloud;

namespace {

// Looking along -y, orthographic, framing the fixed box [-3, 3]^3: image
// columns are proportional to world x.
struct SideView {
  scene::Scene scene = scene::scene_of({{"formula", "x^2 + y^2 + z^2 - 1"}, {}});
  scene::Run run;
  scene::View view;
  SideView() {
    scene.box = runtime::Box{{-3, -3, -3}, {3, 3, 3}};
    scene.clip = scene::Expression{"clip", "x"};
    run.depth = 7;
    view.width = view.height = 200;
    view.direction = std::array<double, 2>{90, 0};
    view.orthographic = true;
    view.framing = render::Framing::Box;
  }
};

// How many columns hold a covered pixel, from the first to the last.
int covered_width(const render::Image& image) {
  int first = image.width, last = -1;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.pixel(x, y)[3] > 0) {
        first = std::min(first, x);
        last = std::max(last, x);
      }
    }
  }
  return last - first + 1;
}

}  // namespace

TEST_CASE("an exploded sphere clipped by x draws the moved half out to x = 2, and the kept cloud stays as it was") {
  scene::Session session(testing::source_library(), 2);
  SideView v;
  scene::Scene whole = v.scene;
  whole.clip.reset();
  const int sphere = covered_width(session.image(whole, v.run, v.view).image);  // x from -1 to 1
  const std::vector<float> clipped = session.image(v.scene, v.run, v.view).image.rgba;
  const std::size_t points = session.kept_cloud()->cloud.points.size();

  scene::Scene exploded = v.scene;
  exploded.explode = 1;
  const scene::ImageResult result = session.image(exploded, v.run, v.view);
  CHECK(result.cloud_reused);
  CHECK(result.cloud.points.size() == points);
  // x from -1 to 2: one and a half times the sphere's width, within a few pixels
  CHECK(std::abs(covered_width(result.image) - sphere * 3 / 2) <= 3);

  exploded.explode.reset();
  const scene::ImageResult again = session.image(exploded, v.run, v.view);
  CHECK(again.cloud_reused);
  CHECK(again.image.rgba == clipped);
}

TEST_CASE("a bent clip moves its hidden piece whole, along the mean normal of its cut") {
  scene::Session session(testing::source_library(), 2);
  SideView v;
  // The paraboloid x = 0.3 (y^2 + z^2) cuts the sphere near x = 0.26; by symmetry its mean unit normal
  // over the cut is +x, so the hidden cap (x from 0.26 to 1) moves to x from 1.26 to 2.
  v.scene.clip = scene::Expression{"clip", "x - 0.3*(y^2 + z^2)"};
  const int clipped = covered_width(session.image(v.scene, v.run, v.view).image);
  v.scene.explode = 1;
  const int exploded = covered_width(session.image(v.scene, v.run, v.view).image);
  // the drawing widens from x in [-1, 0.26] to [-1, 2], 1.74 units: more than 1.5 (about 31 pixels a unit)
  CHECK(exploded - clipped > 45);
}

TEST_CASE("shown surfaces are drawn with object numbers of their own, and an exploded scene needs a clip") {
  scene::Session session(testing::source_library(), 2);
  scene::Scene s = scene::scene_of({{"formula", "x^2 + y^2 + z^2 - 1"}, {}});
  s.surfaces.push_back({{"g", "z"}, {}});
  s.curves.push_back({0, 1});
  s.box = runtime::Box{{-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}};
  scene::Run run;
  run.depth = 5;
  const std::size_t first = session.cloud(s, run).cloud.points.size();
  const scene::Scene one_shown = s;
  s.shown = scene::all_surfaces;
  CHECK_FALSE(s == one_shown);
  CHECK(scene::hash_value(s) != scene::hash_value(one_shown));
  const runtime::PointCloud& cloud = session.cloud(s, run).cloud;
  CHECK(session.cloud(s, run).reused);
  std::size_t on_plane = 0;
  for (const runtime::CloudPoint& p : cloud.points) {
    if (p.kind == runtime::ObjectKind::Surface && p.object == 1) {
      ++on_plane;
      CHECK(std::fabs(p.position[2]) < 0.1);
    }
  }
  CHECK(on_plane > 0);
  CHECK(cloud.points.size() == first + on_plane);
  s.explode = 1;
  scene::View view;
  view.width = view.height = 32;
  CHECK_THROWS_AS(session.image(s, run, view), std::invalid_argument);
}
