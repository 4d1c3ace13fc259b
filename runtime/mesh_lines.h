// The parts of a surface that a triangle mesh cannot hold (docs/mesh.md):
// plotting nodes the engine keeps whose edges have no root, as on rays,
// handles and isolated points, where f touches zero without changing sign.
// Connected groups of them become polylines (a skeleton by distance from
// where they touch the mesh), points, or, where they spread in two
// directions, points of a sheet.
#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "isocloud/runtime/engine.h"
#include "vec3.h"

namespace isocloud::runtime::mesh {

// Cells of a lattice of at most 2^21 a side, packed into one key.
inline std::uint64_t cell_key(const Cell& c) {
  return static_cast<std::uint64_t>(c[0]) | (static_cast<std::uint64_t>(c[1]) << 21) | (static_cast<std::uint64_t>(c[2]) << 42);
}

// The 26 offsets of a node's neighbours.
const std::array<Cell, 26>& neighbour_offsets();

// Loose nodes this many nodes apart (on each axis) are one part, and touch
// the mesh nodes as near: pruning drops a node or two of a ray where it
// leaves the surface at a pinch point, and a ray is not to break there.
inline constexpr std::int64_t loose_reach = 2;
// The offsets within loose_reach, but (0, 0, 0).
const std::vector<Cell>& reach_offsets();

struct LooseNode {
  Cell cell;
  Vec3 position;          // the engine's point
  std::int64_t mesh_vertex = -1;  // the nearest mesh vertex of a neighbouring node, if any
  Vec3 mesh_position{};
  double mesh_distance = 0;
};

class LooseNodes {
 public:
  void add(const Cell& cell, const Vec3& position);
  // The node at `cell`, or null.
  LooseNode* find(const Cell& cell);
  const LooseNode* find(const Cell& cell) const;
  // Records a mesh vertex beside the node, keeping the nearest.
  static void attach(LooseNode& node, std::uint32_t vertex, const Vec3& at);
  const std::vector<LooseNode>& nodes() const { return nodes_; }

 private:
  std::vector<LooseNode> nodes_;
  std::unordered_map<std::uint64_t, std::uint32_t> index_;
};

struct LooseParts {
  std::vector<Vec3> vertices;  // of the polylines
  // Each polyline's vertices: an index into `vertices`, or -1 - id for a mesh vertex.
  std::vector<std::vector<std::int64_t>> polylines;
  std::unordered_map<std::int64_t, Vec3> mesh_vertex_at;  // where each mesh vertex named is (for tubes)
  std::vector<Vec3> isolated;
  std::vector<Vec3> unmeshed_points;
  std::uint64_t absorbed = 0;  // small groups beside the mesh: already in it
};

// `side`: a node's sides.
LooseParts loose_parts(const LooseNodes& loose, const Vec3& side);

}  // namespace isocloud::runtime::mesh
