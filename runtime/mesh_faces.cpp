// The faces of the mesh: dual contouring's quads, the triangles at singular
// vertices, and the crossing edges (docs/mesh.md, steps 6 and 7).
#include <algorithm>

#include "slab_mesher.h"

namespace isocloud::runtime::mesh {

// Dual contouring's quads: each sign-change edge of the lattice joins the
// vertices of the sheets it belongs to in the four nodes around it, in the
// order that faces f > 0. Each node makes the quads of the three edges from
// its lowest corner, whose other nodes are in this slab or the last one's
// top layer; an edge on the box's boundary, with fewer nodes, makes none.
void SlabMesher::write_quads(const NodeMap& slab) {
  for (const NodeSheets& n : slab.nodes) {
    const NodeSheets* node = &n;
    for (int a = 0; a < 3; ++a) {
      if (node->sheet_of_edge[static_cast<std::size_t>(4 * a)] < 0) continue;
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      // Counter-clockwise about +a: the nodes on the (+b, +c), (-b, +c), (-b, -c) and (+b, -c) sides of the edge.
      constexpr std::array<std::array<int, 2>, 4> around = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
      std::array<std::uint32_t, 4> v{};
      std::array<bool, 4> singular{};
      bool whole = true;
      for (std::size_t k = 0; k < 4 && whole; ++k) {
        Cell cell = node->cell;
        cell[static_cast<std::size_t>(b)] -= around[k][0];
        cell[static_cast<std::size_t>(c)] -= around[k][1];
        const NodeSheets* other = node_at(slab, cell);
        const int edge = 4 * a + around[k][0] + 2 * around[k][1];
        whole = other != nullptr && other->sheet_of_edge[static_cast<std::size_t>(edge)] >= 0;
        if (!whole) break;
        const auto sheet = static_cast<std::size_t>(other->sheet_of_edge[static_cast<std::size_t>(edge)]);
        v[k] = other->id[sheet];
        singular[k] = (other->flags[sheet] & OnSingularity) != 0;
      }
      if (!whole) continue;
      // f rises along +a when the edge's lower end is negative: the order faces +a.
      if (!negative(node->corner[0])) std::swap(v[1], v[3]), std::swap(singular[1], singular[3]);
      write_quad(v, singular);
    }
  }
}

void SlabMesher::write_quad(std::array<std::uint32_t, 4> v, const std::array<bool, 4>& singular) {
  // A diagonal welded shut leaves no area: the quad is two triangles back to back.
  if (v[0] == v[2] || v[1] == v[3]) return;
  // Split along the diagonal whose ends are not both singular where one is
  // not, so that a crossing's quads keep their sides on the crossing.
  const bool split02 = !(singular[0] && singular[2]) || (singular[1] && singular[3]);
  const std::array<std::array<std::size_t, 3>, 2> halves =
      split02 ? std::array<std::array<std::size_t, 3>, 2>{{{0, 1, 2}, {0, 2, 3}}} : std::array<std::array<std::size_t, 3>, 2>{{{1, 2, 3}, {1, 3, 0}}};
  for (const auto& h : halves) {
    const std::array<std::uint32_t, 3> t = {v[h[0]], v[h[1]], v[h[2]]};
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;  // a side welded shut
    if (!(singular[h[0]] || singular[h[1]] || singular[h[2]])) {
      sink_.triangle(t);
      ++stats_.triangles;
      continue;
    }
    std::array<std::uint32_t, 3> sorted = t;
    std::sort(sorted.begin(), sorted.end());
    auto& [first, copies] = singular_triangles_[sorted];
    if (copies++ == 0) first = t;
  }
}

// The slab's triangles at singular vertices. Welds can give two quads the
// same three vertices, back to back: such a pair holds no area and is left
// out (a single one stays), which keeps every edge's count even.
void SlabMesher::write_singular_triangles() {
  for (const auto& [sorted, triangle] : singular_triangles_) {
    if (triangle.second % 2 == 0) continue;
    const std::array<std::uint32_t, 3>& t = triangle.first;
    sink_.triangle(t);
    ++stats_.triangles;
    for (std::size_t k = 0; k < 3; ++k) {
      const auto [lo, hi] = std::minmax(t[k], t[(k + 1) % 3]);
      ++singular_edges_[static_cast<std::uint64_t>(lo) << 32 | hi];
    }
  }
  singular_triangles_.clear();
}

// A mesh edge that four quads share is where two sheets cross. The edge
// joins the vertices of two nodes across a face, and its quads are those of
// the face's sign-change edges whose sheets are those two vertices': each
// node counts them on its three lower faces, whose other nodes are known.
// Edges at a singular vertex are counted over the triangles instead
// (write_singular_crossings), since welds change their quads.
void SlabMesher::write_crossings(const NodeMap& slab) {
  for (const NodeSheets& node : slab.nodes)
    for (int a = 0; a < 3; ++a) {
      Cell below = node.cell;
      --below[static_cast<std::size_t>(a)];
      const NodeSheets* other = node_at(slab, below);
      if (other == nullptr) continue;
      std::array<std::array<int, 4>, 4> quads{};  // by the sheets of this node and the other
      for (int e = 0; e < 12; ++e) {
        const int lower = edge_lower_corner(e);
        if (e / 4 == a || ((lower >> a) & 1) != 0 || node.sheet_of_edge[static_cast<std::size_t>(e)] < 0) continue;
        const int across = edge_index(e / 4, lower | (1 << a));
        const int theirs = other->sheet_of_edge[static_cast<std::size_t>(across)];
        if (theirs >= 0) ++quads[static_cast<std::size_t>(node.sheet_of_edge[static_cast<std::size_t>(e)])][static_cast<std::size_t>(theirs)];
      }
      for (std::size_t mine = 0; mine < 4; ++mine)
        for (std::size_t theirs = 0; theirs < 4; ++theirs) {
          const bool singular = (other->flags[theirs] & OnSingularity) != 0 || (node.flags[mine] & OnSingularity) != 0;
          if (quads[mine][theirs] < 4 || singular) continue;
          const std::array<std::uint32_t, 2> v = {other->id[theirs], node.id[mine]};
          sink_.line(v, MeshEdgeKind::Crossing);
          ++stats_.crossing_edges;
        }
    }
}

// The crossing edges at singular vertices, counted over the triangles: more
// than two triangles on an edge.
void SlabMesher::write_singular_crossings() {
  std::vector<std::uint64_t> crossing;
  for (const auto& [edge, triangles] : singular_edges_)
    if (triangles >= 3) crossing.push_back(edge);
  std::sort(crossing.begin(), crossing.end());
  for (std::uint64_t e : crossing) {
    const std::array<std::uint32_t, 2> v = {static_cast<std::uint32_t>(e >> 32), static_cast<std::uint32_t>(e & 0xffffffffU)};
    sink_.line(v, MeshEdgeKind::Crossing);
  }
  stats_.crossing_edges += crossing.size();
}

}  // namespace isocloud::runtime::mesh
