// The octree-and-prune engine on surfaces with known answers.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <set>

#include "isocloud/ir/interpreter.h"
#include "isocloud/parser/parser.h"
#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/surface_compiler.h"
#include "support/random_expressions.h"

using namespace isocloud;

namespace {

struct Surface {
  ir::Graph graph;
  ir::NodeId root;
  explicit Surface(const std::string& formula)
      : root(parser::parse_formula(graph, parser::make_source("test", formula))) {}
};

runtime::PointCloud run(Surface& s, int depth, double half_width, bool prune = true,
                        runtime::ExclusionTest test = runtime::ExclusionTest::Interval, int threads = 0) {
  runtime::EngineOptions options;
  options.box = {{-half_width, -half_width, -half_width}, {half_width, half_width, half_width}};
  options.depth = depth;
  options.prune = prune;
  options.threads = threads;
  return runtime::generate(runtime::compile_surface(s.graph, s.root, test), options);
}

double cell_width(int depth, double half_width) { return 2 * half_width / std::ldexp(1.0, depth); }

// For a ray along `axis` over coordinates in [from, to]: whether every cell
// along it holds a point within `radius` of the axis.
bool ray_without_gaps(const runtime::PointCloud& cloud, int axis, double from, double to, double h, double radius) {
  std::set<long> cells;
  for (const auto& p : cloud.points) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    if (std::fabs(p.position[a]) <= radius && std::fabs(p.position[b]) <= radius)
      cells.insert(std::lround(std::floor(p.position[axis] / h)));
  }
  for (long c = std::lround(std::ceil(from / h)); c < std::lround(std::floor(to / h)); ++c) {
    if (!cells.contains(c)) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("a sphere: every point within a node diagonal, about four times as many per depth") {
  Surface s("x^2 + y^2 + z^2 - 0.64");
  std::size_t previous = 0;
  for (int depth = 5; depth <= 8; ++depth) {
    const runtime::PointCloud cloud = run(s, depth, 1.0);
    const double diagonal = std::sqrt(3.0) * cell_width(depth, 1.0);
    for (const auto& p : cloud.points) {
      const double r = std::hypot(p.position[0], p.position[1], p.position[2]);
      if (std::fabs(r - 0.8) > diagonal) FAIL_CHECK("point at radius " << r);
      // the normal is the outward radial direction
      const double dot = (p.normal[0] * p.position[0] + p.normal[1] * p.position[1] + p.normal[2] * p.position[2]) / r;
      CHECK(dot > 0.99);
    }
    if (previous > 0) {
      const double growth = static_cast<double>(cloud.points.size()) / static_cast<double>(previous);
      CHECK(growth > 3.5);
      CHECK(growth < 4.5);
    }
    previous = cloud.points.size();
  }
}

TEST_CASE("Steiner's Roman surface: its three rays are whole and thin with pruning") {
  Surface s("x^2 y^2 + y^2 z^2 + z^2 x^2 - x y z");
  const int depth = 7;
  const double h = cell_width(depth, 1.0);
  const runtime::PointCloud cloud = run(s, depth, 1.0);
  for (int axis = 0; axis < 3; ++axis) {
    CAPTURE(axis);
    CHECK(ray_without_gaps(cloud, axis, 0.5, 1.0, h, 2 * h));
    CHECK(ray_without_gaps(cloud, axis, -1.0, -0.5, h, 2 * h));
  }
  // beyond the body (|coordinates| <= 1/2) there is nothing but the rays
  for (const auto& p : cloud.points) {
    const float* q = p.position;
    for (int axis = 0; axis < 3; ++axis) {
      if (std::fabs(q[axis]) > 0.55)
        CHECK((std::fabs(q[(axis + 1) % 3]) <= 2 * h && std::fabs(q[(axis + 2) % 3]) <= 2 * h));
    }
  }
}

TEST_CASE("without pruning the rays are thicker: pruning is what thins them") {
  Surface s("x^2 y^2 + y^2 z^2 + z^2 x^2 - x y z");
  const int depth = 7;
  const double h = cell_width(depth, 1.0);
  const auto count_thick = [&](const runtime::PointCloud& cloud) {
    int thick = 0;
    for (const auto& p : cloud.points)
      thick += std::fabs(p.position[0]) > 0.55 && std::hypot(p.position[1], p.position[2]) > 2 * h;
    return thick;
  };
  const runtime::PointCloud pruned = run(s, depth, 1.0, true);
  const runtime::PointCloud unpruned = run(s, depth, 1.0, false);
  CHECK(count_thick(pruned) == 0);
  CHECK(count_thick(unpruned) > 0);
  CHECK(pruned.points.size() < unpruned.points.size());
}

TEST_CASE("the Whitney umbrella's handle, the negative z axis, is whole and thin") {
  Surface s("x^2 - y^2 z");
  const int depth = 7;
  const double h = cell_width(depth, 1.0);
  const runtime::PointCloud cloud = run(s, depth, 1.0);
  CHECK(ray_without_gaps(cloud, 2, -1.0, -4 * h, h, 2 * h));
  for (const auto& p : cloud.points) {
    if (p.position[2] < -3 * h) CHECK((std::fabs(p.position[0]) <= 2 * h && std::fabs(p.position[1]) <= 2 * h));
  }
}

TEST_CASE("the apex of the cone is present") {
  Surface s("x^2 + y^2 - z^2");
  for (int depth : {6, 7}) {
    const runtime::PointCloud cloud = run(s, depth, 1.0);
    const double diagonal = std::sqrt(3.0) * cell_width(depth, 1.0);
    bool apex = false;
    for (const auto& p : cloud.points) apex = apex || std::hypot(p.position[0], p.position[1], p.position[2]) <= diagonal;
    CHECK(apex);
  }
}

TEST_CASE("no false exclusion: every root on random lines has a point within a node diagonal") {
  std::mt19937 rng(101);
  std::uniform_real_distribution<double> t(-1, 1);
  const int depth = 6;
  const double diagonal = std::sqrt(3.0) * cell_width(depth, 1.0);
  int roots = 0;
  for (int e = 0; e < 12; ++e) {
    Surface s("0");
    s.root = s.graph.sub(testing::random_expression(s.graph, rng, {.max_depth = 4, .functions = e % 2 == 1}),
                         s.graph.constant(0.1 * e));
    ir::Interpreter f(ir::Tape(s.graph, std::vector<ir::NodeId>{s.root}));
    for (auto test : {runtime::ExclusionTest::Interval, runtime::ExclusionTest::MeanValue, runtime::ExclusionTest::Affine}) {
      const runtime::PointCloud cloud = run(s, depth, 1.0, false, test);
      std::mt19937 lines(7);
      for (int l = 0; l < 200; ++l) {
        std::array<double, 3> a{t(lines), t(lines), t(lines)}, b{t(lines), t(lines), t(lines)};
        double fa = f(a[0], a[1], a[2]);
        const double fb = f(b[0], b[1], b[2]);
        if (!(std::isfinite(fa) && std::isfinite(fb) && fa * fb < 0)) continue;
        for (int i = 0; i < 60; ++i) {
          std::array<double, 3> m{};
          for (int k = 0; k < 3; ++k) m[k] = 0.5 * (a[k] + b[k]);
          const double fm = f(m[0], m[1], m[2]);
          if (std::isnan(fm)) break;
          if ((fm < 0) == (fa < 0)) a = m, fa = fm;
          else b = m;
        }
        if (std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]) > 1e-9) continue;  // a jump, not a root
        ++roots;
        bool near = false;
        for (const auto& p : cloud.points)
          near = near || std::hypot(p.position[0] - a[0], p.position[1] - a[1], p.position[2] - a[2]) <= diagonal;
        if (!near) FAIL_CHECK("a root at " << a[0] << "," << a[1] << "," << a[2] << " has no point near it");
      }
    }
  }
  CHECK(roots > 300);
}

// The oracle: f at every corner of the plot grid, by the interpreter; a cell
// holds the surface by point sampling when its corners change sign, unless
// its zeros only touch an upper face, which the cell across holds.
std::set<std::array<long, 3>> sign_change_cells(Surface& s, int depth, double half_width) {
  ir::Interpreter f(ir::Tape(s.graph, std::vector<ir::NodeId>{s.root}));
  const long n = 1L << depth;
  const double h = cell_width(depth, half_width);
  std::vector<double> value(static_cast<std::size_t>((n + 1) * (n + 1) * (n + 1)));
  const auto at = [&](long i, long j, long k) { return static_cast<std::size_t>(i + (n + 1) * (j + (n + 1) * k)); };
  for (long k = 0; k <= n; ++k)
    for (long j = 0; j <= n; ++j)
      for (long i = 0; i <= n; ++i) {
        const auto x = [&](long c) { return -half_width + h * static_cast<double>(c); };
        value[at(i, j, k)] = f(x(i), x(j), x(k));
      }
  // Whether the cell's zeros only touch one of its upper faces from one side
  // (inside the box): the cell across holds them.
  const auto touches_upper_face_only = [&](long i, long j, long k) {
    const long cell[3] = {i, j, k};
    for (int axis = 0; axis < 3; ++axis) {
      if (cell[axis] == n - 1) continue;
      bool lower_positive = true, lower_negative = true, upper_positive = true, upper_negative = true;
      for (int c = 0; c < 8; ++c) {
        const double v = value[at(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2))];
        if (((c >> axis) & 1) != 0) {
          upper_positive = upper_positive && v >= 0;
          upper_negative = upper_negative && v <= 0;
        } else {
          lower_positive = lower_positive && v > 0;
          lower_negative = lower_negative && v < 0;
        }
      }
      if ((lower_positive && upper_positive) || (lower_negative && upper_negative)) return true;
    }
    return false;
  };
  std::set<std::array<long, 3>> cells;
  for (long k = 0; k < n; ++k)
    for (long j = 0; j < n; ++j)
      for (long i = 0; i < n; ++i) {
        bool negative = false, positive = false;
        for (int c = 0; c < 8; ++c) {
          const double v = value[at(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2))];
          negative = negative || v <= 0;
          positive = positive || v >= 0;
        }
        if (negative && positive && !touches_upper_face_only(i, j, k)) cells.insert({i, j, k});
      }
  return cells;
}

TEST_CASE("property: the sign-change points are exactly the grid's sign-change cells, with or without pruning") {
  std::mt19937 rng(2027);
  const int depth = 5;
  const double h = cell_width(depth, 1.0);
  for (int e = 0; e < 16; ++e) {
    Surface s("0");
    s.root = s.graph.sub(testing::random_expression(s.graph, rng, {.max_depth = 4, .functions = false}),
                         s.graph.constant(0.05 * e));
    const std::set<std::array<long, 3>> expected = sign_change_cells(s, depth, 1.0);
    for (bool prune : {false, true}) {
      runtime::EngineOptions options;
      options.depth = depth;
      options.prune = prune;
      options.render_point = runtime::RenderPoint::Center;
      const runtime::PointCloud cloud =
          runtime::generate(runtime::compile_surface(s.graph, s.root, runtime::ExclusionTest::MeanValue), options);
      std::set<std::array<long, 3>> found;
      for (const auto& p : cloud.points) {
        if ((p.flags & runtime::SignChange) == 0) continue;
        std::array<long, 3> cell{};
        for (int a = 0; a < 3; ++a) cell[a] = std::lround(std::floor((p.position[a] + 1.0) / h));
        CHECK(found.insert(cell).second);
      }
      CHECK_MESSAGE(found == expected, "surface " << e << (prune ? " with" : " without") << " pruning");
    }
  }
}

// docs/algorithm.md, "Children tested by their parent's form".
TEST_CASE("above the plot depth every child is tested or excluded by its parent's form, which only the mean-value test has") {
  Surface steiner("x^2 y^2 + y^2 z^2 + z^2 x^2 - x y z");
  const int depth = 8;
  for (auto test : {runtime::ExclusionTest::MeanValue, runtime::ExclusionTest::Interval}) {
    const runtime::PointCloud cloud = run(steiner, depth, 1.0, true, test);
    std::uint64_t by_parent = 0;
    for (int d = 1; d < depth; ++d) {
      const runtime::DepthStats& s = cloud.stats.depths[static_cast<std::size_t>(d)];
      CHECK(s.interval_evaluations + s.excluded_by_parent == 8 * cloud.stats.depths[static_cast<std::size_t>(d) - 1].nodes);
      by_parent += s.excluded_by_parent;
    }
    by_parent += cloud.stats.depths[depth].excluded_by_parent;
    if (test == runtime::ExclusionTest::MeanValue) {
      CHECK(by_parent > 10000);
    } else {
      CHECK(by_parent == 0);
    }
  }
}

TEST_CASE("the same point set with 1 and 2 threads") {
  Surface s("x^2 y^2 + y^2 z^2 + z^2 x^2 - x y z");
  const runtime::PointCloud one = run(s, 7, 1.0, true, runtime::ExclusionTest::Interval, 1);
  const runtime::PointCloud two = run(s, 7, 1.0, true, runtime::ExclusionTest::Interval, 2);
  REQUIRE(one.points.size() == two.points.size());
  CHECK(std::memcmp(one.points.data(), two.points.data(), one.points.size() * sizeof(runtime::CloudPoint)) == 0);
  CHECK(one.stats.plotting_nodes == two.stats.plotting_nodes);
}

// Two threads finish their tasks out of order, and a task's points wait in
// its worker's arena until those before it are in the cloud; the arenas are
// then written again. The cloud is in task order all the same.
TEST_CASE("the same points in the same order with 1 and 2 threads, in a cloud of millions") {
  Surface s("(x^2 + y^2 + z^2 - 0.7)^2 * (x^2 + y^2 + z^2 - 0.3) - 0.0001");
  const runtime::PointCloud one = run(s, 9, 1.0, true, runtime::ExclusionTest::Interval, 1);
  const runtime::PointCloud two = run(s, 9, 1.0, true, runtime::ExclusionTest::Interval, 2);
  REQUIRE(one.points.size() > 2'000'000);
  REQUIRE(two.points.size() == one.points.size());
  CHECK(std::memcmp(one.points.data(), two.points.data(), one.points.size() * sizeof(runtime::CloudPoint)) == 0);
  CHECK(two.octree.cells == one.octree.cells);
}

TEST_CASE("a point budget stops the run with a partial result and says so") {
  Surface s("x^2 + y^2 + z^2 - 0.64");
  runtime::EngineOptions options;
  options.depth = 8;
  options.max_points = 1000;
  const runtime::PointCloud cloud = runtime::generate(runtime::compile_surface(s.graph, s.root, runtime::ExclusionTest::Interval), options);
  CHECK(cloud.points.size() <= 1000);
  CHECK(cloud.stats.stopped == runtime::StopReason::PointBudget);
  std::atomic<bool> cancel{true};
  options.max_points = 100'000'000;
  options.cancel = &cancel;
  CHECK(runtime::generate(runtime::compile_surface(s.graph, s.root, runtime::ExclusionTest::Interval), options).stats.stopped ==
        runtime::StopReason::Cancelled);
}

TEST_CASE("poles on the lattice give no NaN or infinite points") {
  // 1/x is infinite on the lattice plane x = 0, where corner values are +-inf.
  Surface s("1/x + 1/y + 1/z");
  for (auto render_point : {runtime::RenderPoint::Centroid, runtime::RenderPoint::Center}) {
    runtime::EngineOptions options;
    options.depth = 6;
    options.render_point = render_point;
    const runtime::PointCloud cloud =
        runtime::generate(runtime::compile_surface(s.graph, s.root, runtime::ExclusionTest::MeanValue), options);
    CHECK(cloud.points.size() > 1000);
    for (const auto& p : cloud.points) {
      for (int a = 0; a < 3; ++a) REQUIRE(std::isfinite(p.position[a]));
    }
  }
}

TEST_CASE("singular flags: none on smooth surfaces, all along a curve where two sheets cross") {
  for (const char* smooth : {"x^2 + y^2 + z^2 - 0.64", "(x^2 + y^2 + z^2 + 0.25 - 0.04)^2 - 4*0.25*(x^2 + y^2)"}) {
    Surface s(smooth);
    std::size_t singular = 0;
    for (const auto& p : run(s, 7, 1.0).points) singular += (p.flags & runtime::Singular) != 0;
    CAPTURE(std::string(smooth));
    CHECK(singular == 0);
  }
  // The planes x = 0 and y = 0 cross along the z axis; the box is off the
  // lattice's symmetry so that no corner lies on them.
  Surface planes("(x - 0.013) (y + 0.007)");
  runtime::EngineOptions options;
  options.box = {{-1, -1, -1}, {1, 1, 1}};
  options.depth = 6;
  const runtime::PointCloud cloud =
      runtime::generate(runtime::compile_surface(planes.graph, planes.root, runtime::ExclusionTest::MeanValue), options);
  const double h = cell_width(6, 1.0);
  std::set<long> marked;
  for (const auto& p : cloud.points) {
    if ((p.flags & runtime::Singular) != 0 && std::hypot(p.position[0] - 0.013, p.position[1] + 0.007) <= h)
      marked.insert(std::lround(std::floor(p.position[2] / h)));
  }
  CHECK(marked.size() == 64);  // every node along the crossing
}

TEST_CASE("every point records its plot depth, kind and object") {
  Surface s("x^2 + y^2 + z^2 - 0.64");
  for (int depth : {4, 6}) {
    const runtime::PointCloud cloud = run(s, depth, 1.0);
    REQUIRE(!cloud.points.empty());
    for (const auto& p : cloud.points) {
      CHECK(p.depth == depth);
      CHECK(p.kind == runtime::ObjectKind::Surface);
      CHECK(p.object == 0);
    }
  }
}

namespace {

bool same_points(const runtime::PointCloud& a, const runtime::PointCloud& b) {
  return a.points.size() == b.points.size() &&
         std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(runtime::CloudPoint)) == 0;
}

}  // namespace

// Steiner's surface at depth 6 run on the whole box and on the part of it
// that `restrict` sets in the options, with each point at its node's centre
// (so that a point names its node).
struct WholeAndPart {
  runtime::EngineOptions options;
  runtime::PointCloud whole, part;
};

template <class Restrict>
WholeAndPart whole_and_part(Restrict restrict_to) {
  Surface s("x^2 y^2 + y^2 z^2 + z^2 x^2 - x y z");
  const runtime::SurfaceFunctions f = runtime::compile_surface(s.graph, s.root, runtime::ExclusionTest::MeanValue);
  WholeAndPart r;
  r.options.depth = 6;
  r.options.render_point = runtime::RenderPoint::Center;
  r.whole = runtime::generate(f, r.options);
  restrict_to(r.options);
  r.part = runtime::generate(f, r.options);
  return r;
}

TEST_CASE("a region gives exactly the whole box's points in the nodes meeting it") {
  const auto [options, whole, part] = whole_and_part([](runtime::EngineOptions& o) {
    o.region = runtime::Box{{0.1, -0.7, -0.2}, {0.9, 0.3, 0.6}};
  });
  const double h = cell_width(6, 1.0);
  runtime::PointCloud expected;
  for (const auto& p : whole.points) {
    bool meets = true;
    for (std::size_t a = 0; a < 3; ++a) {
      const double lo = std::floor((p.position[a] + 1.0) / h) * h - 1.0;
      meets = meets && lo <= options.region->hi[a] && lo + h >= options.region->lo[a];
    }
    if (meets) expected.points.push_back(p);
  }
  CHECK(part.points.size() > 100);
  CHECK(part.points.size() < whole.points.size());
  CHECK(same_points(part, expected));
}

TEST_CASE("half-spaces (a view's frustum) give exactly the whole box's points in the nodes meeting them") {
  // A wedge through the box: two oblique planes.
  const auto [options, whole, part] = whole_and_part([](runtime::EngineOptions& o) {
    o.half_spaces = {{{1, 1, 0.5}, 0.2}, {{-0.3, 1, -1}, 0.4}};
  });
  const double h = cell_width(6, 1.0);
  runtime::PointCloud expected;
  for (const auto& p : whole.points) {
    bool meets = true;
    for (const runtime::HalfSpace& half : options.half_spaces) {
      // The node's corners, each checked: the node meets the half-space if one lies in it.
      bool some_corner = false;
      for (int c = 0; c < 8; ++c) {
        double v = half.offset;
        for (std::size_t a = 0; a < 3; ++a) {
          const double lo = std::floor((p.position[a] + 1.0) / h) * h - 1.0;
          v += half.normal[a] * (((c >> a) & 1) != 0 ? lo + h : lo);
        }
        some_corner = some_corner || v >= 0;
      }
      meets = meets && some_corner;
    }
    if (meets) expected.points.push_back(p);
  }
  CHECK(part.points.size() > 100);
  CHECK(part.points.size() < whole.points.size() * 3 / 4);
  CHECK(same_points(part, expected));
}

TEST_CASE("resuming a kept octree on a sub-box two levels deeper gives a fresh run's points there") {
  Surface steiner("x^2 y^2 + y^2 z^2 + z^2 x^2 - x y z");
  Surface ring("(x^2 + y^2 + z^2 + 0.25 - 0.04)^2 - 4*0.25*(x^2 + y^2)");
  for (Surface* s : {&steiner, &ring}) {
    const runtime::SurfaceFunctions f = runtime::compile_surface(s->graph, s->root, runtime::ExclusionTest::MeanValue);
    const runtime::ImplicitSet set{{std::cref(f)}, runtime::ObjectKind::Surface, 0};
    runtime::EngineOptions options;
    options.depth = 6;
    options.region = runtime::Box{{-0.8, -0.8, -0.8}, {0.6, 0.5, 0.7}};
    const runtime::PointCloud coarse = runtime::generate(set, options);
    CHECK(coarse.octree.depth == 2);
    CHECK(!coarse.octree.cells.empty());
    runtime::EngineOptions deeper = options;
    deeper.depth = 8;
    deeper.region = runtime::Box{{0.05, -0.6, -0.3}, {0.55, 0.1, 0.4}};
    const runtime::PointCloud resumed = runtime::resume(set, coarse.octree, deeper);
    const runtime::PointCloud fresh = runtime::generate(set, deeper);
    CHECK(resumed.points.size() > 100);
    CHECK(same_points(resumed, fresh));
    CHECK(resumed.octree.cells == fresh.octree.cells);
    CHECK(resumed.stats.plotting_nodes == fresh.stats.plotting_nodes);
    deeper.box.hi[0] = 1.5;
    CHECK_THROWS_AS(runtime::resume(set, coarse.octree, deeper), std::invalid_argument);
  }
}

// lo + (hi - lo) is not 1.3: the root, kept at depth 4, has the lattice's box in
// a fresh run and in a resumed one, and so the same form for its children.
TEST_CASE("resuming from the root's level on a box whose lattice end is not its upper bound gives a fresh run's points") {
  Surface steiner("x^2 y^2 + y^2 z^2 + z^2 x^2 - x y z");
  const runtime::SurfaceFunctions f = runtime::compile_surface(steiner.graph, steiner.root, runtime::ExclusionTest::MeanValue);
  const runtime::ImplicitSet set{{std::cref(f)}, runtime::ObjectKind::Surface, 0};
  runtime::EngineOptions options;
  options.box = runtime::Box{{-1.1, -1.1, -1.1}, {1.3, 1.3, 1.3}};
  options.depth = 4;
  const runtime::PointCloud coarse = runtime::generate(set, options);
  REQUIRE(coarse.octree.depth == 0);
  runtime::EngineOptions deeper = options;
  deeper.depth = 7;
  deeper.region = runtime::Box{{-0.2, -0.9, -0.5}, {1.3, 0.4, 1.3}};
  const runtime::PointCloud resumed = runtime::resume(set, coarse.octree, deeper);
  CHECK(resumed.points.size() > 100);
  CHECK(same_points(resumed, runtime::generate(set, deeper)));
}
