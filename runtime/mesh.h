// Triangle meshes from the engine's plotting nodes (docs/mesh.md): dual
// contouring over the nodes with a sign change, one vertex per sheet of a
// node, placed on the surface from its edge roots and gradients, with the
// sheets of a node merged where they cross; the nodes the mesh cannot hold
// (rays, isolated points) become polylines and points, or with thickening,
// tubes and spheres. The mesh streams to a sink slab by slab, so memory is
// bounded by a slab of nodes, and by the singular curves, not by the mesh.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/surface_functions.h"

namespace isocloud::runtime {

enum MeshVertexFlag : std::uint8_t {
  OnSingularity = 1,  // where sheets cross, or at another singular point: no meaningful normal (0)
  OnLine = 2,         // a vertex of a polyline (a ray, a handle)
  IsolatedPoint = 4,  // a point of the surface with nothing of it near
  OnThickening = 8,   // a vertex of a tube or sphere that --thicken made
  // A point of the zero set that is neither meshed nor on a line or at an
  // isolated point: nodes spread in two directions where f keeps its sign
  // (f = g^2), or a strip along the edge of f's domain. Written as a point.
  UnmeshedPoint = 16,
};

struct MeshVertex {
  std::array<float, 3> position;
  std::array<float, 3> normal;  // unit gradient (outward: towards f > 0); 0 at singular vertices, lines and points
  std::uint8_t flags;
};

enum class MeshEdgeKind : std::uint8_t {
  Line = 0,      // a segment of a polyline
  Crossing = 1,  // a mesh edge shared by the four triangles of two crossing sheets
};

// Where a mesh goes as it is made. Vertex ids count the vertex() calls from
// 0; every id a later call names has been given already.
class MeshSink {
 public:
  virtual ~MeshSink() = default;
  virtual void vertex(const MeshVertex& v) = 0;
  // Counter-clockwise seen from f > 0.
  virtual void triangle(const std::array<std::uint32_t, 3>& v) = 0;
  // A polyline through the vertices in order (at least two), or one
  // crossing edge (two).
  virtual void line(std::span<const std::uint32_t> v, MeshEdgeKind kind) = 0;
  // An isolated point of the surface.
  virtual void point(std::uint32_t v) = 0;
};

// The deepest mesh: 4096 nodes a side.
inline constexpr int max_mesh_depth = 12;

struct MeshOptions {
  EngineOptions engine;  // box, depth, pruning, threads, cancel, progress
  double thicken = 0;    // > 0: polylines become tubes and points spheres of this radius
  // Nodes per slab along z: what memory holds at once. A slab whose engine
  // run passes 4 million points is halved, so memory stays bounded.
  int slab_layers = 32;
};

struct MeshStats {
  std::uint64_t vertices = 0, triangles = 0;
  std::uint64_t crossing_edges = 0;
  std::uint64_t lines = 0, line_segments = 0;
  std::uint64_t isolated_points = 0;
  // Nodes with no sign change, not thin enough for a line nor small enough
  // for a point, written as points (UnmeshedPoint).
  std::uint64_t unmeshed_points = 0;
  std::uint64_t surface_triangles = 0;  // of the surface, not of thickening
  std::uint64_t tubes = 0, spheres = 0;  // made by thickening
  std::uint64_t mesh_nodes = 0;          // nodes with a sign change on an edge
  std::uint64_t line_nodes = 0;          // nodes that went into lines and points
  double engine_seconds = 0, seconds = 0;
  StopReason stopped = StopReason::Finished;
};

// The mesh of f = 0 in options.engine.box at options.engine.depth. Its
// lattice is the box's moved by a fixed irrational fraction of a node down
// each axis (docs/mesh.md), so that no plane, line or point that a formula's
// symmetry puts on the box's lattice lies on the mesh's. Throws
// std::invalid_argument for invalid options.
MeshStats mesh_surface(const SurfaceFunctions& f, const MeshOptions& options, MeshSink& sink);

// A sink that keeps the mesh in memory (tests, previews, benchmarks).
struct MeshBuffer final : MeshSink {
  struct Line {
    std::vector<std::uint32_t> vertices;
    MeshEdgeKind kind;
  };
  std::vector<MeshVertex> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<Line> lines;
  std::vector<std::uint32_t> points;

  void vertex(const MeshVertex& v) override { vertices.push_back(v); }
  void triangle(const std::array<std::uint32_t, 3>& v) override { triangles.push_back(v); }
  void line(std::span<const std::uint32_t> v, MeshEdgeKind kind) override { lines.push_back({{v.begin(), v.end()}, kind}); }
  void point(std::uint32_t v) override { points.push_back(v); }
};

}  // namespace isocloud::runtime
