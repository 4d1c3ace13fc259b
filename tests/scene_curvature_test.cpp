// Curvature surfaces through the session: the unit sphere as a curvature
// surface, and the boxes of formulas that name a library surface.
#include <doctest/doctest.h>

#include <cmath>

#include "isocloud/scene/box_fitting.h"
#include "isocloud/scene/session.h"
#include "support/library.h"

using namespace isocloud;

namespace {

scene::Run run_at(int depth) {
  scene::Run run;
  run.depth = depth;
  run.test = runtime::ExclusionTest::Interval;
  return run;
}

double diagonal(const runtime::Box& box, int depth) {
  double d2 = 0;
  for (std::size_t a = 0; a < 3; ++a) d2 += std::pow(std::ldexp(box.hi[a] - box.lo[a], -depth), 2);
  return std::sqrt(d2);
}

}  // namespace

TEST_CASE("gauss(x^2+y^2+z^2-1) - 1 = 0 is the unit sphere") {
  scene::Session session(testing::source_library(), 2);
  scene::Scene scene = scene::scene_of({{"formula", "gauss(x^2+y^2+z^2-1) - 1"}, {}});
  // K is undefined (0/0) at the origin, kept off the lattice here.
  scene.box = runtime::Box{{-1.7, -1.7, -1.7}, {2.3, 2.3, 2.3}};
  const scene::CloudResult result = session.cloud(scene, run_at(6));
  REQUIRE(result.cloud.points.size() > 100);
  const double tolerance = diagonal(result.box, 6);
  int on_sphere = 0;
  for (const runtime::CloudPoint& p : result.cloud.points) {
    const double r = std::hypot(p.position[0], p.position[1], p.position[2]);
    // The only other point is K's pole at the origin, where grad f = 0 and the
    // plotted sign form (ir/sign_form.h) vanishes too; it is singular.
    if (r <= tolerance) {
      CHECK((p.flags & runtime::Singular) != 0);
    } else {
      CHECK(std::abs(r - 1) <= tolerance);
      ++on_sphere;
    }
  }
  CHECK(on_sphere + 1 >= static_cast<int>(result.cloud.points.size()));
}

TEST_CASE("a curvature surface outgrowing its named surface's box gets a box that holds it") {
  // K(sphere) = 1/|p|^2, so K = 1/4 is the sphere of radius 2, beyond the sphere's box of +-1.5.
  scene::Session session(testing::source_library(), 2);
  const scene::Scene scene = scene::scene_of({{"formula", "gauss(@sphere) - 0.25"}, {}});
  const scene::Run run = run_at(6);
  const runtime::Box box = session.box_of(scene, run);
  const ir::NodeId f = session.load(scene.surfaces.front()).root;
  const runtime::SurfaceFunctions& functions = session.functions(f, run.test, run.backend);
  CHECK(scene::reaches_boundary(functions, runtime::Box{{-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}}));
  CHECK_FALSE(scene::reaches_boundary(functions, box));
  for (std::size_t a = 0; a < 3; ++a) {
    CHECK(box.lo[a] == doctest::Approx(-1.5 * scene::box_growth));
    CHECK(box.hi[a] == doctest::Approx(1.5 * scene::box_growth));
  }
  const scene::CloudResult result = session.cloud(scene, run);
  REQUIRE(result.cloud.points.size() > 100);
  const double cell = std::ldexp(box.hi[0] - box.lo[0], -run.depth);
  for (const runtime::CloudPoint& p : result.cloud.points) {
    for (std::size_t a = 0; a < 3; ++a) {
      CHECK(p.position[a] > box.lo[a] + cell);
      CHECK(p.position[a] < box.hi[a] - cell);
    }
  }
}

TEST_CASE("a named surface's box stays as it is where its zero set fits, and an explicit box is kept") {
  scene::Session session(testing::source_library(), 2);
  scene::Scene scene = scene::scene_of({{"formula", "@sphere"}, {}});
  const runtime::Box own = session.box_of(scene, run_at(6));
  CHECK(own == runtime::Box{{-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}});
  scene.surfaces.front().formula.text = "gauss(@sphere) - 0.25";
  const runtime::Box given{{-1, -2, -3}, {1, 2, 3}};
  scene.box = given;
  CHECK(session.box_of(scene, run_at(6)) == given);
}

TEST_CASE("a zero set that outgrows every widening stops at the largest box") {
  scene::Session session(testing::source_library(), 2);
  // y^2 + z^2 - x^2 = 1, a hyperboloid, meets every box about the origin.
  const scene::Scene scene = scene::scene_of({{"formula", "@sphere - 2x^2"}, {}});
  const runtime::Box box = session.box_of(scene, run_at(6));
  CHECK(box.hi[0] == doctest::Approx(1.5 * scene::max_box_growth));
}
