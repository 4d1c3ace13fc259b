// The session's contours: a scene value that leaves the cloud as it is, and
// the contour points of a field with a known zero set.
#include <cmath>

#include <doctest/doctest.h>

#include "isocloud/scene/session.h"
#include "support/library.h"

using namespace isocloud;

TEST_CASE("a contour changes the scene's hash but not its cloud, and its points lie on the level") {
  scene::Session session(testing::source_library(), 2);
  scene::Scene plain = scene::scene_of({{"formula", "x^2 + y^2 + z^2 - 1"}, {}});
  scene::Run run;
  run.depth = 6;
  scene::Scene contoured = plain;
  scene::Contour c;
  c.field.text = "z";
  c.levels = {0.25};
  contoured.contours.push_back(c);
  CHECK(scene::hash_value(plain) != scene::hash_value(contoured));
  CHECK_FALSE(session.cloud(plain, run).reused);
  CHECK(session.cloud(contoured, run).reused);
  const runtime::PointList points = session.contour_points(contoured, run);
  REQUIRE(points.size() > 50);
  const double node = 4.0 / 64;  // the formula's box is [-2, 2]^3
  for (const runtime::CloudPoint& p : points) {
    CHECK(std::abs(p.position[2] - 0.25) <= node);
    CHECK(std::abs(std::hypot(p.position[0], p.position[1], p.position[2]) - 1) <= node);
  }
  contoured.contours.front().field.text = "x +* y";
  CHECK_THROWS_AS(session.contour_points(contoured, run), parser::FormulaError);
}
