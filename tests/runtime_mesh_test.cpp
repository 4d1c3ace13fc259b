// The mesher against surfaces with analytic answers, checked with an edge
// map of the test's own (tests/mesh/ checks the written files with Open3D
// and a checker of their own). Random placements come from fixed seeds.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>

#include "isocloud/parser/parser.h"
#include "isocloud/runtime/mesh.h"
#include "isocloud/runtime/surface_compiler.h"

using namespace isocloud;

namespace {

using Vec = std::array<double, 3>;

struct Meshed {
  runtime::MeshBuffer mesh;
  runtime::MeshStats stats;
  double diagonal;  // of a node
};

Meshed mesh_of(const std::string& formula, int depth, double thicken = 0, int threads = 0, int slab_layers = 32,
               std::size_t max_points = runtime::default_point_budget) {
  ir::Graph graph;
  const ir::NodeId f = parser::parse_formula(graph, parser::make_source("test", formula));
  runtime::MeshOptions options;
  options.engine.depth = depth;
  options.engine.threads = threads;
  options.thicken = thicken;
  options.slab_layers = slab_layers;
  options.engine.max_points = max_points;
  Meshed m;
  m.stats = runtime::mesh_surface(runtime::compile_surface(graph, f, runtime::ExclusionTest::MeanValue), options, m.mesh);
  m.diagonal = std::sqrt(3.0) * 2.0 / std::ldexp(1.0, depth);
  return m;
}

Vec position(const runtime::MeshBuffer& m, std::uint32_t v) {
  const auto& p = m.vertices[v].position;
  return {p[0], p[1], p[2]};
}

std::string number(double v) { return "(" + std::to_string(v) + ")"; }

// Undirected edges by how many triangles share them, and directed edges by use.
struct Topology {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> faces_of_edge;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::size_t vertices_used = 0;
  std::size_t components = 0;

  explicit Topology(const runtime::MeshBuffer& m) {
    std::vector<std::uint32_t> parent(m.vertices.size());
    std::iota(parent.begin(), parent.end(), 0U);
    const std::function<std::uint32_t(std::uint32_t)> find = [&](std::uint32_t i) { return parent[i] == i ? i : parent[i] = find(parent[i]); };
    std::set<std::uint32_t> used;
    for (const auto& t : m.triangles)
      for (std::size_t k = 0; k < 3; ++k) {
        const std::uint32_t a = t[k], b = t[(k + 1) % 3];
        ++faces_of_edge[std::minmax(a, b)];
        ++directed[{a, b}];
        used.insert(a);
        parent[find(a)] = find(b);
      }
    vertices_used = used.size();
    std::set<std::uint32_t> roots;
    for (std::uint32_t v : used) roots.insert(find(v));
    components = roots.size();
  }
  long euler(const runtime::MeshBuffer& m) const {
    return static_cast<long>(vertices_used) - static_cast<long>(faces_of_edge.size()) + static_cast<long>(m.triangles.size());
  }
  bool manifold() const {
    return std::all_of(faces_of_edge.begin(), faces_of_edge.end(), [](const auto& e) { return e.second == 2; });
  }
  bool oriented() const {
    return std::all_of(directed.begin(), directed.end(), [](const auto& e) { return e.second == 1; });
  }
  // No edge bounds a single triangle: a crossing's edges have four.
  bool closed() const {
    return std::all_of(faces_of_edge.begin(), faces_of_edge.end(), [](const auto& e) { return e.second % 2 == 0; });
  }
};

std::size_t repeated_positions(const runtime::MeshBuffer& m) {
  std::set<std::array<float, 3>> seen;
  std::size_t repeated = 0;
  for (const auto& v : m.vertices) repeated += seen.insert(v.position).second ? 0 : 1;
  return repeated;
}

// A random rotation's matrix (rows), from a random unit quaternion.
std::array<Vec, 3> random_rotation(std::mt19937& random) {
  std::normal_distribution<double> n;
  double q[4] = {n(random), n(random), n(random), n(random)};
  const double len = std::hypot(std::hypot(q[0], q[1]), std::hypot(q[2], q[3]));
  for (double& c : q) c /= len;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
           {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
           {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}

// The rotated and moved coordinate u_i = R_i . (p - c), as a formula.
std::string coordinate(const std::array<Vec, 3>& r, const Vec& c, std::size_t i) {
  return "(" + number(r[i][0]) + "*(x-" + number(c[0]) + ")+" + number(r[i][1]) + "*(y-" + number(c[1]) + ")+" + number(r[i][2]) + "*(z-" + number(c[2]) + "))";
}

}  // namespace

TEST_CASE("meshes of random spheres are closed, edge-manifold, oriented outward and on the surface") {
  std::mt19937 random(16);
  std::uniform_real_distribution<double> centre(-0.3, 0.3), radius(0.3, 0.6);
  for (int i = 0; i < 6; ++i) {
    const Vec c = {centre(random), centre(random), centre(random)};
    const double r = radius(random);
    const std::string f = "(x-" + number(c[0]) + ")^2+(y-" + number(c[1]) + ")^2+(z-" + number(c[2]) + ")^2-" + number(r * r);
    const Meshed m = mesh_of(f, 6);
    CAPTURE(f);
    const Topology t(m.mesh);
    CHECK(t.manifold());
    CHECK(t.oriented());
    CHECK(t.components == 1);
    CHECK(t.euler(m.mesh) == 2);
    CHECK(repeated_positions(m.mesh) == 0);
    double farthest = 0;
    int inward = 0;
    for (std::uint32_t v = 0; v < m.mesh.vertices.size(); ++v) {
      const Vec p = position(m.mesh, v);
      const Vec d = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
      farthest = std::max(farthest, std::fabs(std::hypot(d[0], d[1], d[2]) - r));
      const auto& n = m.mesh.vertices[v].normal;
      inward += n[0] * d[0] + n[1] * d[1] + n[2] * d[2] > 0 ? 0 : 1;
    }
    // Projected onto f = 0, far within the node diagonal the issue allows.
    CHECK(farthest < 0.01 * m.diagonal);
    CHECK(inward == 0);
    // Each triangle faces out: counter-clockwise seen from f > 0.
    int facing_in = 0;
    for (const auto& tri : m.mesh.triangles) {
      const Vec a = position(m.mesh, tri[0]), b = position(m.mesh, tri[1]), e = position(m.mesh, tri[2]);
      const Vec u = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w = {e[0] - a[0], e[1] - a[1], e[2] - a[2]};
      const Vec n = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      facing_in += n[0] * (a[0] - c[0]) + n[1] * (a[1] - c[1]) + n[2] * (a[2] - c[2]) > 0 ? 0 : 1;
    }
    CHECK(facing_in == 0);
  }
}

TEST_CASE("meshes of randomly turned tori have Euler characteristic 0") {
  std::mt19937 random(17);
  std::uniform_real_distribution<double> centre(-0.2, 0.2), tube(0.15, 0.25);
  for (int i = 0; i < 4; ++i) {
    const auto r = random_rotation(random);
    const Vec c = {centre(random), centre(random), centre(random)};
    const double a = 0.5, b = tube(random);
    const std::string u = coordinate(r, c, 0), v = coordinate(r, c, 1), w = coordinate(r, c, 2);
    const std::string f = "(" + u + "^2+" + v + "^2+" + w + "^2+" + number(a * a - b * b) + ")^2-4*" + number(a * a) + "*(" + u + "^2+" + v + "^2)";
    const Meshed m = mesh_of(f, 7);
    const Topology t(m.mesh);
    CHECK(t.manifold());
    CHECK(t.oriented());
    CHECK(t.components == 1);
    CHECK(t.euler(m.mesh) == 0);
    double farthest = 0;
    for (std::uint32_t k = 0; k < m.mesh.vertices.size(); ++k) {
      const Vec p = position(m.mesh, k);
      const Vec d = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
      const double pu = r[0][0] * d[0] + r[0][1] * d[1] + r[0][2] * d[2], pv = r[1][0] * d[0] + r[1][1] * d[1] + r[1][2] * d[2];
      const double pw = r[2][0] * d[0] + r[2][1] * d[1] + r[2][2] * d[2];
      farthest = std::max(farthest, std::fabs(std::hypot(std::hypot(pu, pv) - a, pw) - b));
    }
    CHECK(farthest < 0.01 * m.diagonal);
  }
}

TEST_CASE("crossing planes are one mesh, with their crossing edges marked on the line") {
  std::mt19937 random(18);
  for (int i = 0; i < 4; ++i) {
    const auto r = random_rotation(random);
    const Vec c = {0.1 * i, -0.05 * i, 0.02};
    const std::string f = coordinate(r, c, 0) + "*" + coordinate(r, c, 1);
    const Meshed m = mesh_of(f, 5);
    const Topology t(m.mesh);
    CHECK(t.components == 1);
    std::size_t crossings = 0, off_line = 0;
    for (const auto& line : m.mesh.lines) {
      if (line.kind != runtime::MeshEdgeKind::Crossing) continue;
      ++crossings;
      for (std::uint32_t v : line.vertices) {
        const Vec p = position(m.mesh, v);
        const Vec d = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
        const double pu = r[0][0] * d[0] + r[0][1] * d[1] + r[0][2] * d[2], pv = r[1][0] * d[0] + r[1][1] * d[1] + r[1][2] * d[2];
        off_line += std::hypot(pu, pv) < m.diagonal ? 0 : 1;
      }
    }
    // Marked where the crossing's vertex is found (docs/mesh.md): along part of the line.
    CHECK(crossings >= 4);
    CHECK(off_line == 0);
    CHECK(crossings == m.stats.crossing_edges);
  }
}

namespace {

const std::string steiner = "x^2*y^2 + y^2*z^2 + z^2*x^2 - x*y*z";

}  // namespace

TEST_CASE("Steiner's surface is one piece, and its six half-rays are polylines over their whole length") {
  const Meshed m = mesh_of(steiner, 7);
  const Topology t(m.mesh);
  CHECK(t.components == 1);
  CHECK(t.closed());
  std::size_t polylines = 0;
  std::set<std::pair<int, int>> rays;  // (axis, side)
  for (const auto& line : m.mesh.lines) {
    if (line.kind != runtime::MeshEdgeKind::Line) continue;
    ++polylines;
    double lo = INFINITY, hi = -INFINITY;
    int axis = -1;
    for (std::uint32_t v : line.vertices) {
      const Vec p = position(m.mesh, v);
      const int a = static_cast<int>(std::max_element(p.begin(), p.end(), [](double x, double y) { return std::fabs(x) < std::fabs(y); }) - p.begin());
      if (axis < 0) axis = a;
      CHECK(a == axis);
      double off = 0;
      for (int k = 0; k < 3; ++k) off = k == a ? off : std::hypot(off, p[static_cast<std::size_t>(k)]);
      // The line's own vertices follow the ray; an end on the mesh is its vertex nearest the line.
      CHECK(off < ((m.mesh.vertices[v].flags & runtime::OnLine) != 0 ? 1 : 2) * m.diagonal);
      lo = std::min(lo, std::fabs(p[static_cast<std::size_t>(a)])), hi = std::max(hi, std::fabs(p[static_cast<std::size_t>(a)]));
    }
    // From the pinch point at 1/2 to the box's face at 1, within two node diagonals.
    CHECK(lo < 0.5 + 2 * m.diagonal);
    CHECK(hi > 1 - 2 * m.diagonal);
    rays.insert({axis, position(m.mesh, line.vertices.back())[static_cast<std::size_t>(axis)] > 0 ? 1 : 0});
  }
  CHECK(polylines == 6);
  CHECK(rays.size() == 6);
  CHECK(m.stats.isolated_points == 0);
  CHECK(m.stats.unmeshed_points == 0);
}

TEST_CASE("thickened, Steiner's surface and its rays are closed, with no lines left") {
  const Meshed m = mesh_of(steiner, 6, 0.02);
  CHECK(Topology(m.mesh).closed());
  CHECK(m.stats.tubes == 6);
  CHECK(std::none_of(m.mesh.lines.begin(), m.mesh.lines.end(), [](const auto& l) { return l.kind == runtime::MeshEdgeKind::Line; }));
}

TEST_CASE("an isolated zero is a point, and a sphere's thickening of it is closed") {
  // f >= 0 about the origin, zero there; a sphere elsewhere.
  const std::string f = "(x^2+y^2+z^2)*((x-0.5)^2+y^2+z^2-0.09)";
  const Meshed m = mesh_of(f, 6);
  REQUIRE(m.mesh.points.size() == 1);
  const Vec p = position(m.mesh, m.mesh.points[0]);
  CHECK(std::hypot(p[0], p[1], p[2]) < m.diagonal);
  CHECK((m.mesh.vertices[m.mesh.points[0]].flags & runtime::IsolatedPoint) != 0);
  const Meshed thick = mesh_of(f, 6, 0.03);
  CHECK(thick.stats.spheres == 1);
  CHECK(thick.mesh.points.empty());
  CHECK(Topology(thick.mesh).closed());
}

TEST_CASE("the mesh is the same for any thread count and slab thickness") {
  const Meshed a = mesh_of(steiner, 6, 0, 1, 32), b = mesh_of(steiner, 6, 0, 2, 5);
  REQUIRE(a.mesh.vertices.size() == b.mesh.vertices.size());
  CHECK(a.mesh.triangles.size() == b.mesh.triangles.size());
  std::multiset<std::array<float, 3>> pa, pb;
  for (const auto& v : a.mesh.vertices) pa.insert(v.position);
  for (const auto& v : b.mesh.vertices) pb.insert(v.position);
  CHECK(pa == pb);
  CHECK(a.stats.crossing_edges == b.stats.crossing_edges);
  CHECK(a.stats.lines == b.stats.lines);
}

TEST_CASE("slabs too full for the point budget are halved, and the mesh is the same") {
  const Meshed whole = mesh_of("x^2+y^2+z^2-0.5", 7), halved = mesh_of("x^2+y^2+z^2-0.5", 7, 0, 0, 32, 4000);
  CHECK(halved.stats.stopped == runtime::StopReason::Finished);
  REQUIRE(whole.mesh.vertices.size() == halved.mesh.vertices.size());
  CHECK(std::equal(whole.mesh.triangles.begin(), whole.mesh.triangles.end(), halved.mesh.triangles.begin()));
  const Meshed starved = mesh_of("x^2+y^2+z^2-0.5", 7, 0, 0, 32, 100);
  CHECK(starved.stats.stopped == runtime::StopReason::PointBudget);
}

TEST_CASE("a function without a zero in the box meshes nothing") {
  const Meshed m = mesh_of("x^2+y^2+z^2+1", 5);
  CHECK(m.stats.mesh_nodes == 0);
  CHECK(m.mesh.vertices.empty());
  CHECK(m.mesh.triangles.empty());
}
