#include "isocloud/scene/contour_nodes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace isocloud::scene {

namespace {

constexpr std::size_t chunk = 2048;
constexpr float nan = std::numeric_limits<float>::quiet_NaN();

// The twelve edges of a cube as pairs of corners (bit k of a corner: +side along axis k).
constexpr std::array<std::array<int, 2>, 12> edges = {{{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3}, {4, 6}, {5, 7},
                                                       {0, 4}, {1, 5}, {2, 6}, {3, 7}}};

glm::dvec3 vec(const float* v) { return {v[0], v[1], v[2]}; }

// A point's node polygon: its vertices in order around it, g at each, and
// a basis (u, w) of the plane they are ordered in.
struct Polygon {
  std::vector<glm::dvec3> vertices;
  std::vector<double> g;
  glm::dvec3 u, w;
};

// Two unit vectors spanning the plane normal to n (n = 0: the xy plane).
void plane_basis(glm::dvec3 n, glm::dvec3& u, glm::dvec3& w) {
  if (glm::dot(n, n) == 0) n = {0, 0, 1};
  n = glm::normalize(n);
  const glm::dvec3 other = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  u = glm::normalize(glm::cross(n, other));
  w = glm::cross(n, u);
}

// The polygons of points [first, last), with f and g each evaluated in one batch.
class PolygonBuilder {
 public:
  explicit PolygonBuilder(const NodeLattice& lattice)
      : lattice_(lattice), side_(std::max({lattice.box.hi[0] - lattice.box.lo[0], lattice.box.hi[1] - lattice.box.lo[1],
                                           lattice.box.hi[2] - lattice.box.lo[2]})) {}

  std::vector<Polygon> build(const runtime::PointList& points, std::size_t first, std::size_t last) const {
    std::vector<double> x, y, z;
    std::vector<std::array<double, 3>> origin(last - first);
    std::vector<double> h(last - first);
    for (std::size_t i = first; i < last; ++i) {
      const double s = std::ldexp(side_, -points[i].depth);
      for (std::size_t a = 0; a < 3; ++a)
        origin[i - first][a] = lattice_.box.lo[a] + std::floor((points[i].position[a] - lattice_.box.lo[a]) / s) * s;
      h[i - first] = s;
      for (int c = 0; c < 8; ++c) {
        x.push_back(origin[i - first][0] + ((c & 1) != 0 ? s : 0));
        y.push_back(origin[i - first][1] + ((c & 2) != 0 ? s : 0));
        z.push_back(origin[i - first][2] + ((c & 4) != 0 ? s : 0));
      }
    }
    std::vector<double> f(x.size());
    if (!f.empty()) lattice_.f(f.size(), x.data(), y.data(), z.data(), f.data());
    std::vector<Polygon> polygons(last - first);
    std::vector<double> rx, ry, rz;
    for (std::size_t k = 0; k < polygons.size(); ++k) {
      if (points[first + k].kind != runtime::ObjectKind::Surface || points[first + k].object != 0) continue;
      for (const auto& [a, b] : edges) {
        const double fa = f[8 * k + static_cast<std::size_t>(a)], fb = f[8 * k + static_cast<std::size_t>(b)];
        if (!(std::isfinite(fa) && std::isfinite(fb)) || (fa < 0) == (fb < 0)) continue;
        const double t = fa / (fa - fb);
        const std::size_t ia = 8 * k + static_cast<std::size_t>(a), ib = 8 * k + static_cast<std::size_t>(b);
        polygons[k].vertices.push_back({x[ia] + t * (x[ib] - x[ia]), y[ia] + t * (y[ib] - y[ia]), z[ia] + t * (z[ib] - z[ia])});
      }
      order(polygons[k], points[first + k]);
      for (const glm::dvec3& v : polygons[k].vertices) rx.push_back(v.x), ry.push_back(v.y), rz.push_back(v.z);
    }
    std::vector<double> g(rx.size());
    if (!g.empty()) lattice_.g(g.size(), rx.data(), ry.data(), rz.data(), g.data());
    std::size_t next = 0;
    for (Polygon& p : polygons) {
      p.g.assign(g.begin() + static_cast<std::ptrdiff_t>(next), g.begin() + static_cast<std::ptrdiff_t>(next + p.vertices.size()));
      next += p.vertices.size();
    }
    return polygons;
  }

 private:
  // Sorts the vertices by angle about their centroid in the point's tangent plane.
  static void order(Polygon& polygon, const runtime::CloudPoint& point) {
    plane_basis(vec(point.normal), polygon.u, polygon.w);
    glm::dvec3 centre(0);
    for (const glm::dvec3& v : polygon.vertices) centre += v / static_cast<double>(polygon.vertices.size());
    const auto angle = [&](const glm::dvec3& v) { return std::atan2(glm::dot(v - centre, polygon.w), glm::dot(v - centre, polygon.u)); };
    std::sort(polygon.vertices.begin(), polygon.vertices.end(), [&](const glm::dvec3& a, const glm::dvec3& b) { return angle(a) < angle(b); });
  }

  const NodeLattice& lattice_;
  double side_;
};

// Calls visit(i, polygon) for every point i, in parallel over chunks of
// `chunk` points (point i in chunk i / chunk), one thread per chunk.
template <class Visit>
void for_each_polygon(const runtime::PointList& points, const NodeLattice& lattice, Visit&& visit) {
  const PolygonBuilder builder(lattice);
  tbb::task_arena arena(lattice.threads > 0 ? lattice.threads : tbb::this_task_arena::max_concurrency());
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, (points.size() + chunk - 1) / chunk, [&](std::size_t c) {
      const std::size_t first = c * chunk;
      const std::vector<Polygon> polygons = builder.build(points, first, std::min(points.size(), first + chunk));
      for (std::size_t k = 0; k < polygons.size(); ++k) visit(first + k, polygons[k]);
    });
  });
}

// g's least and greatest value at the vertices where it is defined (NaN: nowhere).
std::array<double, 2> range_of(const Polygon& polygon) {
  std::array<double, 2> r{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  for (double g : polygon.g) {
    if (!std::isfinite(g)) continue;
    r[0] = std::isnan(r[0]) ? g : std::min(r[0], g);
    r[1] = std::isnan(r[1]) ? g : std::max(r[1], g);
  }
  return r;
}

// g ~ a + b_u s + b_w t over the vertices at (s, t) in the plane about the
// point, by least squares (a little ridge on the slopes keeps a thin
// polygon's fit finite).
render::NodeField fit(const Polygon& polygon, const glm::dvec3& point) {
  const std::array<double, 2> range = range_of(polygon);
  if (std::isnan(range[0])) return {nan, {0, 0, 0}, nan, nan};
  double m[3][3] = {}, r[3] = {};
  for (std::size_t k = 0; k < polygon.vertices.size(); ++k) {
    const double g = polygon.g[k];
    if (!std::isfinite(g)) continue;
    const glm::dvec3 d = polygon.vertices[k] - point;
    const double row[3] = {1, glm::dot(d, polygon.u), glm::dot(d, polygon.w)};
    for (int i = 0; i < 3; ++i) {
      r[i] += row[i] * g;
      for (int j = 0; j < 3; ++j) m[i][j] += row[i] * row[j];
    }
  }
  const double ridge = 1e-9 * (m[1][1] + m[2][2]) + 1e-300;
  m[1][1] += ridge, m[2][2] += ridge;
  const auto det = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double d = det(m);
  double solution[3];
  for (int c = 0; c < 3; ++c) {  // Cramer's rule
    double a[3][3];
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) a[i][j] = j == c ? r[i] : m[i][j];
    }
    solution[c] = det(a) / d;
  }
  const glm::dvec3 gradient = solution[1] * polygon.u + solution[2] * polygon.w;
  return {static_cast<float>(solution[0]), {static_cast<float>(gradient.x), static_cast<float>(gradient.y), static_cast<float>(gradient.z)},
          static_cast<float>(range[0]), static_cast<float>(range[1])};
}

// The midpoint of level c's crossings of the polygon's edges.
glm::dvec3 crossing_midpoint(const Polygon& polygon, double c) {
  glm::dvec3 sum(0);
  int n = 0;
  const std::size_t m = polygon.vertices.size();
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t next = (k + 1) % m;
    const double a = polygon.g[k] - c, b = polygon.g[next] - c;
    if (!(std::isfinite(a) && std::isfinite(b)) || (a < 0) == (b < 0)) continue;
    sum += polygon.vertices[k] + (a / (a - b)) * (polygon.vertices[next] - polygon.vertices[k]);
    ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : polygon.vertices.front();
}

}  // namespace

std::vector<render::NodeField> node_fields(const runtime::PointList& points, const NodeLattice& lattice) {
  std::vector<render::NodeField> fields(points.size());
  for_each_polygon(points, lattice, [&](std::size_t i, const Polygon& polygon) {
    fields[i] = fit(polygon, vec(points[i].position));
  });
  return fields;
}

runtime::PointList contour_points(const runtime::PointList& points, const NodeLattice& lattice, const std::vector<double>& levels,
                                  std::uint8_t object) {
  std::vector<std::vector<runtime::CloudPoint>> chunks((points.size() + chunk - 1) / chunk);
  for_each_polygon(points, lattice, [&](std::size_t i, const Polygon& polygon) {
    const std::array<double, 2> range = range_of(polygon);
    for (double c : levels) {
      if (!(range[0] <= c && c <= range[1])) continue;
      const glm::dvec3 at = crossing_midpoint(polygon, c);
      runtime::CloudPoint p = points[i];
      p.position[0] = static_cast<float>(at.x), p.position[1] = static_cast<float>(at.y), p.position[2] = static_cast<float>(at.z);
      p.kind = runtime::ObjectKind::Contour;
      p.object = object;
      chunks[i / chunk].push_back(p);
    }
  });
  runtime::PointList out;
  for (const auto& c : chunks) out.insert(out.end(), c.begin(), c.end());
  return out;
}

}  // namespace isocloud::scene
