// The mesher's slabs (docs/mesh.md), internal to runtime/: the engine runs
// on one slab of nodes at a time; the slab's nodes with a sign change get
// their vertices (mesher.cpp), each sign-change edge of the lattice a quad
// of the four nodes around it and the crossing edges (mesh_faces.cpp), and
// the nodes the engine keeps without one wait for the lines and points.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <unordered_map>
#include <vector>

#include <tbb/task_arena.h>

#include "isocloud/runtime/mesh.h"
#include "mesh_cells.h"
#include "mesh_lines.h"
#include "mesh_tubes.h"

namespace isocloud::runtime::mesh {

using Vec = std::array<double, 3>;

// How far the mesher's lattice is moved down from the box's, in node sides
// on each axis: (sqrt 5 - 1) / 4, a fraction no formula's symmetry picks.
inline constexpr double lattice_shift = 0.30901699437494742;

// The box's nodes, moved down by lattice_shift of a node.
Lattice shifted_lattice(const EngineOptions& options);

// One run of the mesher: slabs in z order, each sharing the last one's top
// layers of nodes (kept_), writing to the sink as it goes.
class SlabMesher {
 public:
  SlabMesher(const SurfaceFunctions& f, const MeshOptions& options, MeshSink& sink)
      : f_(f), options_(options), sink_(sink), lattice_(shifted_lattice(options.engine)),
        arena_(options.engine.threads > 0 ? options.engine.threads : tbb::task_arena::automatic) {}

  MeshStats run();

 private:
  struct Candidate {
    Cell cell;
    bool from_engine;
    Vec position;
  };
  // A slab's nodes in (z, y, x) order, found by cell.
  struct NodeMap {
    std::vector<NodeSheets> nodes;
    std::unordered_map<std::uint64_t, std::uint32_t> index;
    void build() {
      index.clear();
      index.reserve(2 * nodes.size());
      for (std::uint32_t i = 0; i < nodes.size(); ++i) index.emplace(cell_key(nodes[i].cell), i);
    }
    const NodeSheets* find(std::uint64_t key) const {
      const auto it = index.find(key);
      return it == index.end() ? nullptr : &nodes[it->second];
    }
  };

  enum class SlabOutcome { Meshed, TooManyPoints, Stopped };
  SlabOutcome mesh_slab(std::int64_t z0, std::int64_t z1);
  std::vector<Candidate> candidates(const PointCloud& cloud, std::int64_t z0, std::int64_t z1,
                                    std::vector<std::array<double, 8>>& corners);
  std::vector<std::array<double, 8>> corners_of(const std::vector<Candidate>& cells);
  std::vector<NodeSheets> analyse(const std::vector<Cell>& cells, const std::vector<std::array<double, 8>>& corners);
  void write_vertices(NodeMap& slab);
  const NodeSheets* weld_to(const NodeMap& slab, const NodeSheets& node, const Vec& at, std::size_t& sheet) const;
  void write_quads(const NodeMap& slab);
  void write_quad(std::array<std::uint32_t, 4> v, const std::array<bool, 4>& singular);
  void write_crossings(const NodeMap& slab);
  void attach_loose(const NodeMap& slab, const std::vector<Cell>& loose, std::int64_t z0);
  void write_singular_triangles();
  void write_singular_crossings();
  void write_loose_parts();
  std::uint32_t write_vertex(const Vec& p, const std::array<float, 3>& n, std::uint8_t flags);
  void write_closed(const ClosedSurface& s);
  const NodeSheets* node_at(const NodeMap& slab, const Cell& c) const;

  const SurfaceFunctions& f_;
  const MeshOptions& options_;
  MeshSink& sink_;
  Lattice lattice_;
  tbb::task_arena arena_;
  NodeMap kept_;  // the last slab's top loose_reach layers of nodes
  LooseNodes loose_;
  // Triangles' edges at singular vertices, by how many triangles have them
  // (where welds join sheets the face rule cannot see it), and the slab's
  // triangles at singular vertices by vertex set. Both grow with the
  // singular curves, not with the mesh.
  std::unordered_map<std::uint64_t, int> singular_edges_;
  std::map<std::array<std::uint32_t, 3>, std::pair<std::array<std::uint32_t, 3>, int>> singular_triangles_;  // this slab's
  std::uint32_t next_id_ = 0;
  MeshStats stats_;
};

}  // namespace isocloud::runtime::mesh
