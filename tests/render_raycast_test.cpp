// The interval ray caster (render/ray_roots.h, render/raycast.h): exact
// silhouettes, thin sheets found, no reported root where f does not vanish,
// and a bounded search where the interval test cannot decide.
#include <cmath>
#include <random>

#include <doctest/doctest.h>
#include <glm/geometric.hpp>

#include "isocloud/codegen/evaluator.h"
#include "isocloud/parser/parser.h"
#include "isocloud/render/raycast.h"
#include "support/library.h"
#include "support/render_fixtures.h"

using namespace isocloud;

namespace {

struct RaySurface {
  ir::Graph graph;
  ir::NodeId root;
  std::shared_ptr<const codegen::Evaluator> f;

  explicit RaySurface(const std::string& formula, codegen::Backend backend = codegen::Backend::Jit) {
    root = parser::parse_formula(graph, parser::make_source("test", formula));
    f = codegen::make_evaluator(graph, root, kernels(), backend);
  }
  RaySurface(ir::Graph&& g, ir::NodeId r) : graph(std::move(g)), root(r), f(codegen::make_evaluator(graph, root, kernels(), codegen::Backend::Jit)) {}

  static codegen::KernelSet kernels() {
    return {.gradient = true, .interval = false, .mean_value = false, .vectorized_intervals = true, .ray = true};
  }
};

render::RayCasting casting_of(const RaySurface& s, const runtime::Box& box, double eps = 1e-9) {
  render::RayCasting c;
  c.surfaces = {s.f};
  c.box = box;
  c.search.eps = eps;
  return c;
}

render::ViewOptions view(bool orthographic, int side = 200) {
  render::ViewOptions v;
  v.width = v.height = side;
  v.orthographic = orthographic;
  return v;
}

}  // namespace

TEST_CASE("a ray-cast sphere's silhouette is its analytic circle to within a pixel, perspective and orthographic") {
  const double r = 0.8;
  const RaySurface sphere("x^2 + y^2 + z^2 - 0.64");
  for (const bool orthographic : {false, true}) {
    CAPTURE(orthographic);
    const render::Camera camera(testing::unit_box, view(orthographic));
    render::FrameBuffer frame;
    runtime::PointList hits;
    const render::RayStats stats = render::cast_rays(casting_of(sphere, testing::unit_box), camera, frame, hits);
    const render::Projected centre = camera.project({0, 0, 0});
    const double d = glm::length(camera.eye());
    // Orthographic: r times the scale. Perspective: the cone from the eye tangent to the sphere.
    const double radius = orthographic ? r * camera.pixels_per_unit(1) : camera.pixels_per_unit(1) * r / std::sqrt(d * d - r * r);
    int inside_missed = 0, outside_hit = 0;
    for (int y = 0; y < camera.height(); ++y) {
      for (int x = 0; x < camera.width(); ++x) {
        const double rho = std::hypot(x + 0.5 - centre.x, y + 0.5 - centre.y);
        const bool hit = !frame.empty_at(frame.index(x, y));
        inside_missed += rho < radius - 1 && !hit;
        outside_hit += rho > radius + 1 && hit;
      }
    }
    CHECK(radius > 40);
    CHECK(inside_missed == 0);
    CHECK(outside_hit == 0);
    CHECK(stats.hits == hits.size());
    CHECK(stats.work.at_limit == 0);
    // Every hit lies on the sphere, facing the eye.
    for (std::size_t i = 0; i < hits.size(); i += 97) {
      const glm::dvec3 p{hits[i].position[0], hits[i].position[1], hits[i].position[2]};
      CHECK(std::abs(glm::length(p) - r) < 1e-6);
      CHECK(glm::dot(glm::dvec3{hits[i].normal[0], hits[i].normal[1], hits[i].normal[2]}, camera.towards_eye(p)) >= -1e-6);
    }
  }
}

TEST_CASE("every back end's ray kernel gives the same picture, hit for hit") {
  const render::Camera camera(testing::unit_box, view(false, 64));
  std::vector<runtime::PointList> pictures;
  for (const codegen::Backend backend : codegen::all_backends) {
    CAPTURE(codegen::backend_name(backend));
    const RaySurface torus("(x^2 + y^2 + z^2 + 0.45)^2 - 2.25 * (x^2 + y^2)", backend);
    render::FrameBuffer frame;
    runtime::PointList hits;
    const render::RayStats stats = render::cast_rays(casting_of(torus, testing::unit_box), camera, frame, hits);
    CHECK(stats.hits > 500);
    pictures.push_back(hits);
  }
  for (std::size_t b = 1; b < pictures.size(); ++b) {
    REQUIRE(pictures[b].size() == pictures[0].size());
    for (std::size_t i = 0; i < pictures[0].size(); ++i) {
      for (int a = 0; a < 3; ++a) CHECK(pictures[b][i].position[a] == pictures[0][i].position[a]);
    }
  }
}

TEST_CASE("a sheet far thinner than a pixel is found wherever a ray crosses it") {
  // f < 0 only between the planes z = 0.1 and z = 0.1 + 1e-6: no sign change at any coarse subdivision.
  const RaySurface slab("(z - 0.1) * (z - 0.1 - 1e-6)");
  const render::Camera camera(testing::unit_box, view(false, 120));
  render::FrameBuffer frame;
  runtime::PointList hits;
  render::cast_rays(casting_of(slab, testing::unit_box), camera, frame, hits);
  int crossing = 0, missed = 0, off = 0;
  for (int y = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x) {
      const render::Ray ray = camera.ray(x + 0.5, y + 0.5);
      const double t = (0.1 - ray.origin.z) / ray.direction.z;
      const glm::dvec3 p = ray.origin + t * ray.direction;
      if (!(t > 0 && std::abs(p.x) < 0.999 && std::abs(p.y) < 0.999)) continue;
      ++crossing;
      const std::size_t i = frame.index(x, y);
      if (frame.empty_at(i)) {
        ++missed;
        continue;
      }
      off += std::abs(hits[frame.source(i)].position[2] - 0.1) > 2e-6;
    }
  }
  CHECK(crossing > 1000);
  CHECK(missed == 0);
  CHECK(off == 0);
}

TEST_CASE("no false hit: every root found has |f| within the tolerance, checked by the interpreter") {
  std::mt19937 rng(7);
  ir::Graph graph;
  for (const std::string name : {"sphere", "torus", "steiner", "chmutov8", "barth", "boy"}) {
    CAPTURE(name);
    const testing::LoadedSurface loaded = testing::load_surface(graph, name);
    const auto jit = codegen::make_evaluator(graph, loaded.root, RaySurface::kernels(), codegen::Backend::Jit);
    const auto oracle = codegen::make_evaluator(graph, loaded.root, {.gradient = true, .interval = true, .mean_value = false}, codegen::Backend::Interpreter);
    const runtime::Box box{loaded.surface.box.lo, loaded.surface.box.hi};
    const render::Camera camera(box, view(false, 400));
    render::RootSearch search;
    search.eps = 1e-12;
    render::RootWork work;
    std::uniform_real_distribution<double> pixel(0, 400);
    int roots = 0;
    for (int k = 0; k < 1500; ++k) {
      const render::Ray ray = camera.ray(pixel(rng), pixel(rng));
      const auto [near, far] = render::ray_in_box(ray, box);
      if (!(near <= far)) continue;
      const glm::dvec3 entry = ray.origin + near * ray.direction;
      const std::optional<render::Root> root = render::first_root(*jit, entry, ray.direction, far - near, search, work);
      if (!root) continue;
      ++roots;
      const glm::dvec3 p = entry + root->s * ray.direction;
      double g[3];
      const double v = oracle->gradient(p.x, p.y, p.z, g);
      const isocloud_interval e = oracle->interval({p.x, p.x}, {p.y, p.y}, {p.z, p.z});
      const double width = render::root_resolution(search.eps, far - near);
      CHECK(render::vanishes_within(v, {g[0], g[1], g[2]}, 0.5 * (e.hi - e.lo), width));
    }
    CHECK(roots > 50);
  }
}

TEST_CASE("never a missed root: no sign change of f sampled along a ray comes before the root found") {
  std::mt19937 rng(11);
  ir::Graph graph;
  for (const std::string name : {"sphere", "torus", "cyclide", "steiner", "chmutov8", "barth", "boy", "bohemian-star"}) {
    CAPTURE(name);
    const testing::LoadedSurface loaded = testing::load_surface(graph, name);
    const auto f = codegen::make_evaluator(graph, loaded.root, RaySurface::kernels(), codegen::Backend::Jit);
    const runtime::Box box{loaded.surface.box.lo, loaded.surface.box.hi};
    const render::Camera camera(box, view(false, 300));
    std::uniform_real_distribution<double> pixel(0, 300);
    render::RootSearch search;
    render::RootWork work;
    int crossing = 0, missed = 0, late = 0;
    for (int k = 0; k < 400; ++k) {
      const render::Ray ray = camera.ray(pixel(rng), pixel(rng));
      const auto [near, far] = render::ray_in_box(ray, box);
      if (!(near <= far)) continue;
      const glm::dvec3 entry = ray.origin + near * ray.direction;
      const double length = far - near;
      // The oracle: the first change of sign among 5000 samples of f along the ray.
      std::optional<double> first_change;
      double previous = f->point(entry.x, entry.y, entry.z);
      for (int i = 1; i <= 5000 && !first_change; ++i) {
        const double s = length * i / 5000;
        const glm::dvec3 p = entry + s * ray.direction;
        const double v = f->point(p.x, p.y, p.z);
        if ((previous < 0 && v > 0) || (previous > 0 && v < 0)) first_change = s;
        previous = v;
      }
      if (!first_change) continue;
      ++crossing;
      const std::optional<render::Root> root = render::first_root(*f, entry, ray.direction, length, search, work);
      missed += !root;
      late += root && root->s > *first_change + 1e-9;
    }
    CHECK(crossing > 20);
    CHECK(missed == 0);
    CHECK(late == 0);
    CHECK(work.at_limit == 0);
  }
}

TEST_CASE("a pole, across which f changes sign, is not reported as a root") {
  render::RootSearch search;
  render::RootWork work;
  const RaySurface pole("1 / (x - 0.1)");
  CHECK_FALSE(render::first_root(*pole.f, {-1, 0.2, 0.3}, glm::normalize(glm::dvec3{1, 0.1, -0.2}), 1.8, search, work));
  CHECK(work.rejected > 0);
  // x / (r^2 - 1/4): the plane x = 0 is its zero set; the sphere r = 1/2 is a pole.
  const RaySurface plane_and_pole("x / (x*x + y*y + z*z - 0.25)");
  const std::optional<render::Root> root = render::first_root(*plane_and_pole.f, {-1, 0.05, 0}, {1, 0, 0}, 2, search, work);
  REQUIRE(root);
  CHECK(std::abs(root->s - 1) < 1e-9);
}

TEST_CASE("a ray on which the interval test can decide nothing stops at the work limit and reports no root") {
  // f >= 1e-9 everywhere, but written so that the natural enclosure of a segment wider than
  // about 1e-9 holds 0, and its gradient vanishes; sign() rules out the mean-value form.
  const RaySurface undecided("x * (1 + y) - x - x * y + 1e-9 * (2 + sign(x))");
  render::RootSearch search;
  search.eps = 1e-6;  // leaves this wide have enclosures far wider than f
  search.max_segments = 4096;
  render::RootWork work;
  const std::optional<render::Root> root =
      render::first_root(*undecided.f, {-1, -0.3, 0.2}, glm::normalize(glm::dvec3{1, 0.4, 0.1}), 1.5, search, work);
  CHECK_FALSE(root);
  CHECK(work.at_limit == 1);
  CHECK(work.segments <= 4096);
  CHECK(work.rejected > 0);
}

TEST_CASE("the first root on a ray is the nearest, also when a nearer pair of roots has no sign change between them") {
  // Along x: a double root at x = -0.3 (no sign change) before a simple root at x = 0.25.
  const RaySurface f("(x + 0.3)^2 * (x - 0.25)");
  render::RootSearch search;
  render::RootWork work;
  const std::optional<render::Root> root = render::first_root(*f.f, {-1, 0, 0}, {1, 0, 0}, 2, search, work);
  REQUIRE(root);
  CHECK(std::abs(root->s - 0.7) < 1e-4);
  CHECK_FALSE(root->sign_change);
  const std::optional<render::Root> simple = render::first_root(*f.f, {-0.21, 0, 0}, {1, 0, 0}, 1.21, search, work);
  REQUIRE(simple);
  CHECK(std::abs(simple->s - 0.46) < 1e-9);
  CHECK(simple->sign_change);
}

TEST_CASE("roots where the clipping keeps nothing are passed over for the next one") {
  const RaySurface sphere("x^2 + y^2 + z^2 - 0.64");
  render::RootSearch search;
  search.keep = [](const glm::dvec3& p) { return p.x >= 0; };
  render::RootWork work;
  const std::optional<render::Root> root = render::first_root(*sphere.f, {-1, 0, 0}, {1, 0, 0}, 2, search, work);
  REQUIRE(root);
  CHECK(std::abs(root->s - 1.8) < 1e-9);  // the far side, x = 0.8
}

TEST_CASE("root resolution: eps, or 8 units in the last place of the ray's length where eps is finer") {
  CHECK(render::root_resolution(1e-9, 2) == 1e-9);
  CHECK(render::root_resolution(1e-16, 2) == doctest::Approx(8 * std::ldexp(1.0, -51)));
}
