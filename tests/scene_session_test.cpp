// The scene layer: plain values that compare and hash by content, and a
// Session that memoises each stage and runs every front end's pipeline.
#include <atomic>
#include <cmath>
#include <unordered_set>

#include <doctest/doctest.h>

#include "isocloud/scene/session.h"
#include "support/library.h"

using namespace isocloud;

namespace {

scene::Session make_session() { return scene::Session(testing::source_library(), 2); }

scene::Scene formula_scene(const std::string& formula) { return scene::scene_of({{"formula", formula}, {}}); }

scene::Run shallow_run() {
  scene::Run run;
  run.depth = 5;
  return run;
}

scene::View small_view() {
  scene::View view;
  view.width = view.height = 64;
  return view;
}

}  // namespace

TEST_CASE("scene values are equal and hash alike exactly when their contents are") {
  const scene::Scene a = formula_scene("x^2 + y^2 + z^2 - 1");
  scene::Scene b = a;
  CHECK(a == b);
  CHECK(scene::hash_value(a) == scene::hash_value(b));
  std::unordered_set<scene::Scene> scenes = {a};
  b.surfaces.front().defines.push_back("r=2");
  CHECK_FALSE(a == b);
  scenes.insert(b);
  b.clip = scene::Expression{"--clip", "x"};
  scenes.insert(b);
  b.box = runtime::Box{};
  scenes.insert(b);
  CHECK(scenes.size() == 4);
  scene::Run r1, r2;
  r2.backend = codegen::Backend::Interpreter;
  CHECK_FALSE(r1 == r2);
  CHECK(std::unordered_set<scene::Run>{r1, r2}.size() == 2);
  scene::View v1, v2;
  v2.direction = std::array<double, 2>{10, 20};
  CHECK_FALSE(v1 == v2);
  CHECK(std::unordered_set<scene::View>{v1, v2, v1}.size() == 2);
}

TEST_CASE("a changed view re-renders the kept cloud, a changed surface runs the engine again") {
  scene::Session session = make_session();
  const scene::Scene sphere = formula_scene("x^2 + y^2 + z^2 - 1");
  scene::View view = small_view();
  const scene::ImageResult first = session.image(sphere, shallow_run(), view);
  CHECK_FALSE(first.cloud_reused);
  CHECK(first.cloud.points.size() > 100);
  const runtime::PointCloud* cloud = &first.cloud;
  view.direction = std::array<double, 2>{80, 10};
  const scene::ImageResult turned = session.image(sphere, shallow_run(), view);
  CHECK(turned.cloud_reused);
  CHECK(&turned.cloud == cloud);
  scene::Scene coloured = sphere;
  coloured.color_by = scene::Expression{"color", "z"};
  CHECK(session.image(coloured, shallow_run(), view).cloud_reused);
  const scene::ImageResult other = session.image(formula_scene("x^2 + y^2 + z^2 - 0.5"), shallow_run(), view);
  CHECK_FALSE(other.cloud_reused);
}

TEST_CASE("compiled functions are kept per expression, exclusion test and back end") {
  scene::Session session = make_session();
  const ir::NodeId f = session.load({{"formula", "x^2 + y^2 - z"}, {}}).root;
  const runtime::SurfaceFunctions& a = session.functions(f, runtime::ExclusionTest::Interval, codegen::Backend::Jit);
  CHECK(&session.functions(f, runtime::ExclusionTest::Interval, codegen::Backend::Jit) == &a);
  CHECK(&session.functions(f, runtime::ExclusionTest::MeanValue, codegen::Backend::Jit) != &a);
  // The same formula loaded again is the same node of the session's graph.
  CHECK(session.load({{"other", "x^2 + y^2 - z"}, {}}).root == f);
}

TEST_CASE("a parameter changes the surface, the same values load the same surface") {
  scene::Session session = make_session();
  const ir::NodeId r1 = session.load({{"formula", "x^2 + y^2 + z^2 - r^2"}, {"r=1"}}).root;
  const ir::NodeId r2 = session.load({{"formula", "x^2 + y^2 + z^2 - r^2"}, {"r=2"}}).root;
  CHECK(r1 != r2);
  CHECK(session.load({{"formula", "x^2 + y^2 + z^2 - r^2"}, {"r=1"}}).root == r1);
}

TEST_CASE("a cancelled run throws Cancelled and keeps nothing") {
  scene::Session session = make_session();
  const std::atomic<bool> cancel{true};
  session.set_cancel_flag(&cancel);
  CHECK_THROWS_AS(session.cloud(formula_scene("x^2 + y^2 + z^2 - 1"), shallow_run()), scene::Cancelled);
  CHECK_FALSE(session.kept_cloud().has_value());
  session.set_cancel_flag(nullptr);
  CHECK_FALSE(session.cloud(formula_scene("x^2 + y^2 + z^2 - 1"), shallow_run()).reused);
}

TEST_CASE("bad formulas in the scene fail with the place they came from, before the engine runs") {
  scene::Session session = make_session();
  scene::Scene s = formula_scene("x^2 + y^2 + z^2 - 1");
  s.color_by = scene::Expression{"colour", "x +* y"};
  CHECK_THROWS_WITH(session.image(s, shallow_run(), small_view()), doctest::Contains("colour:1:"));
  CHECK_FALSE(session.kept_cloud().has_value());
}

TEST_CASE("a scene's curve between two surfaces adds curve points on both") {
  scene::Session session = make_session();
  scene::Scene s = formula_scene("x^2 + y^2 + z^2 - 1");
  s.surfaces.push_back({{"g", "(x - 1)^2 + y^2 + z^2 - 1"}, {}});
  s.curves.push_back({0, 1});
  s.box = runtime::Box{{-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}};
  scene::Run run;
  run.depth = 6;
  const runtime::PointCloud& cloud = session.cloud(s, run).cloud;
  std::size_t curve = 0;
  for (const runtime::CloudPoint& p : cloud.points) {
    if (p.kind != runtime::ObjectKind::Curve) continue;
    ++curve;
    const double f = p.position[0] * p.position[0] + p.position[1] * p.position[1] + p.position[2] * p.position[2] - 1;
    CHECK(std::fabs(f) < 0.1);
    CHECK(std::fabs(p.position[0] - 0.5) < 0.1);
  }
  CHECK(curve > 20);
  CHECK(curve < cloud.points.size());
}
