#include "mesh_tubes.h"

#include <cmath>
#include <numbers>

#include "vec3.h"

namespace isocloud::runtime::mesh {

namespace {

using Vec = std::array<double, 3>;

constexpr std::uint32_t tube_sides = 12;
constexpr std::uint32_t sphere_stacks = 8, sphere_slices = 12;

// Some unit vector normal to unit t.
Vec normal_to(const Vec& t) {
  const Vec other = std::fabs(t[0]) < 0.9 ? Vec{1, 0, 0} : Vec{0, 1, 0};
  return normalised(cross(t, other));
}

std::uint32_t add_vertex(ClosedSurface& s, const Vec& p, const Vec& n) {
  s.vertices.push_back(p);
  s.normals.push_back(n);
  return static_cast<std::uint32_t>(s.vertices.size() - 1);
}

// The distinct points of the line, in order.
std::vector<Vec> distinct_points(std::span<const Vec> line, double radius) {
  std::vector<Vec> points;
  for (const Vec& p : line)
    if (points.empty() || distance(p, points.back()) > 1e-9 * radius) points.push_back(p);
  return points;
}

// Each point's tangent, the mean of its segments' directions.
std::vector<Vec> tangents(const std::vector<Vec>& points) {
  std::vector<Vec> t(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec before = i > 0 ? normalised(difference(points[i], points[i - 1])) : Vec{0, 0, 0};
    const Vec after = i + 1 < points.size() ? normalised(difference(points[i + 1], points[i])) : Vec{0, 0, 0};
    const Vec sum = {before[0] + after[0], before[1] + after[1], before[2] + after[2]};
    t[i] = dot(sum, sum) > 1e-12 ? normalised(sum) : (i > 0 ? before : after);
  }
  return t;
}

}  // namespace

ClosedSurface tube(std::span<const Vec> line, double radius) {
  const std::vector<Vec> points = distinct_points(line, radius);
  if (points.size() < 2) return sphere(points.empty() ? Vec{0, 0, 0} : points[0], radius);
  const std::vector<Vec> t = tangents(points);
  ClosedSurface s;
  // Rings framed by parallel transport, so the tube does not twist.
  Vec u = normal_to(t[0]);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec along = difference(u, scaled(t[i], dot(u, t[i])));
    u = dot(along, along) > 1e-12 ? normalised(along) : normal_to(t[i]);
    const Vec v = cross(t[i], u);
    for (std::uint32_t k = 0; k < tube_sides; ++k) {
      const double a = 2 * std::numbers::pi * k / tube_sides;
      const Vec radial = {std::cos(a) * u[0] + std::sin(a) * v[0], std::cos(a) * u[1] + std::sin(a) * v[1], std::cos(a) * u[2] + std::sin(a) * v[2]};
      add_vertex(s, {points[i][0] + radius * radial[0], points[i][1] + radius * radial[1], points[i][2] + radius * radial[2]}, radial);
    }
  }
  const auto ring = [](std::size_t i, std::uint32_t k) { return static_cast<std::uint32_t>(i * tube_sides + k % tube_sides); };
  for (std::size_t i = 0; i + 1 < points.size(); ++i)
    for (std::uint32_t k = 0; k < tube_sides; ++k) {
      s.triangles.push_back({ring(i, k), ring(i + 1, k + 1), ring(i + 1, k)});
      s.triangles.push_back({ring(i, k), ring(i, k + 1), ring(i + 1, k + 1)});
    }
  const std::size_t last = points.size() - 1;
  const std::uint32_t start = add_vertex(s, points[0], scaled(t[0], -1)), end = add_vertex(s, points[last], t[last]);
  for (std::uint32_t k = 0; k < tube_sides; ++k) {
    s.triangles.push_back({start, ring(0, k + 1), ring(0, k)});
    s.triangles.push_back({end, ring(last, k), ring(last, k + 1)});
  }
  return s;
}

ClosedSurface sphere(const Vec& centre, double radius) {
  ClosedSurface s;
  const std::uint32_t south = add_vertex(s, {centre[0], centre[1], centre[2] - radius}, {0, 0, -1});
  for (std::uint32_t i = 1; i < sphere_stacks; ++i) {
    const double polar = std::numbers::pi * i / sphere_stacks;
    for (std::uint32_t k = 0; k < sphere_slices; ++k) {
      const double a = 2 * std::numbers::pi * k / sphere_slices;
      const Vec n = {std::sin(polar) * std::cos(a), std::sin(polar) * std::sin(a), -std::cos(polar)};
      add_vertex(s, {centre[0] + radius * n[0], centre[1] + radius * n[1], centre[2] + radius * n[2]}, n);
    }
  }
  const std::uint32_t north = add_vertex(s, {centre[0], centre[1], centre[2] + radius}, {0, 0, 1});
  const auto at = [](std::uint32_t stack, std::uint32_t k) { return 1 + (stack - 1) * sphere_slices + k % sphere_slices; };
  for (std::uint32_t k = 0; k < sphere_slices; ++k) {
    s.triangles.push_back({south, at(1, k + 1), at(1, k)});
    s.triangles.push_back({north, at(sphere_stacks - 1, k), at(sphere_stacks - 1, k + 1)});
    for (std::uint32_t i = 1; i + 1 < sphere_stacks; ++i) {
      s.triangles.push_back({at(i, k), at(i, k + 1), at(i + 1, k + 1)});
      s.triangles.push_back({at(i, k), at(i + 1, k + 1), at(i + 1, k)});
    }
  }
  return s;
}

}  // namespace isocloud::runtime::mesh
