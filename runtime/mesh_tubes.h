// Closed triangle surfaces around what a mesh holds as lines and points,
// so that it can be printed (--thicken): a tube along each polyline, capped
// at both ends, and a sphere at each isolated point. Each is watertight and
// edge-manifold by itself, its triangles counter-clockwise seen from outside.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace isocloud::runtime::mesh {

struct ClosedSurface {
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::array<double, 3>> normals;  // outward, unit
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// A tube of `radius` around the polyline (consecutive repeated points are
// skipped; a polyline of one distinct point gives a sphere).
ClosedSurface tube(std::span<const std::array<double, 3>> line, double radius);
ClosedSurface sphere(const std::array<double, 3>& centre, double radius);

}  // namespace isocloud::runtime::mesh
