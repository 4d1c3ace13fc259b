// The mesher's view of one plotting node (docs/mesh.md): its sign-change
// edges, grouped into sheets as marching cubes' face rule pairs them, and
// one vertex per sheet placed from the edge roots and the gradient there
// (dual contouring's quadratic error function), then moved onto f = 0; the
// sheets of a node merged into one vertex where they cross inside it.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/mesh.h"
#include "isocloud/runtime/surface_functions.h"

namespace isocloud::runtime::mesh {

// A node's twelve edges: edge 4 a + o runs along axis a from the corner
// whose offsets on the next two axes, (a + 1) % 3 and (a + 2) % 3, are the
// bits of o. Corner k is at offset (k & 1, (k >> 1) & 1, k >> 2).
inline constexpr int edge_index(int axis, int lower_corner) {
  return 4 * axis + ((lower_corner >> ((axis + 1) % 3)) & 1) + 2 * ((lower_corner >> ((axis + 2) % 3)) & 1);
}
inline constexpr int edge_lower_corner(int edge) {
  const int axis = edge / 4;
  return ((edge & 1) << ((axis + 1) % 3)) | (((edge >> 1) & 1) << ((axis + 2) % 3));
}

// The mesher's sign of a value: negative, or not (an exact zero counts as
// positive, so a lattice point on the surface makes no sheet of its own).
// NaN is neither: an edge with a NaN end has no root.
inline bool negative(double v) { return v < 0; }
inline bool sign_change(double a, double b) {
  return std::isfinite(a) && std::isfinite(b) && negative(a) != negative(b);
}

// What analyse_nodes finds of a node; it sets every field (the empty
// constructor spares zeroing millions of them first).
struct NodeSheets {
  NodeSheets() {}  // NOLINT: deliberately not = default
  Cell cell;
  std::array<double, 8> corner;
  std::array<std::int8_t, 12> sheet_of_edge;  // -1: no root on the edge
  int sheets;
  std::array<std::array<double, 3>, 4> vertex;
  std::array<std::array<float, 3>, 4> normal;
  std::array<std::uint8_t, 4> flags;
  std::array<std::uint32_t, 4> id;  // given when written
};

// The node lattice: the mesher's box and depth (rules::lattice_coordinate).
struct Lattice {
  Box box;
  int depth;
  double coordinate(std::size_t axis, std::int64_t i) const;
  std::array<double, 3> corner(const Cell& cell, int k) const;
  std::array<double, 3> side() const;  // of a node
  // The node holding p (clamped into the box's cells).
  Cell cell_of(const std::array<double, 3>& p) const;
  std::int64_t cells() const { return std::int64_t{1} << depth; }
};

// f at the corners of the cells, in one batch.
std::vector<std::array<double, 8>> corner_values(const SurfaceFunctions& f, const Lattice& lattice, std::span<const Cell> cells);

// Whether some edge has a root (sign_change).
bool has_sign_change(const std::array<double, 8>& corner);

// The sheets and vertices of nodes that have a sign change, into `out` (as
// many as cells), in one batch of evaluations per step; called from several
// threads at once on disjoint spans.
void analyse_nodes(const SurfaceFunctions& f, const Lattice& lattice, std::span<const Cell> cells,
                   std::span<const std::array<double, 8>> corners, std::span<NodeSheets> out);

}  // namespace isocloud::runtime::mesh
