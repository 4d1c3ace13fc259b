// Meshes as files: binary PLY (vertices with normals and flags, triangles,
// and the polylines and crossing edges as an edge element), Wavefront OBJ
// (v, vn, f, l, p) and binary STL (triangles only). Each streams what its
// sink is given, so that the memory a mesh takes does not grow with it where
// the format allows (STL alone keeps the vertex positions), and appears whole
// or not at all (codegen/output_file.h).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>

#include "isocloud/codegen/output_file.h"
#include "isocloud/runtime/mesh.h"

namespace isocloud::runtime {

enum class MeshFormat { Ply, Obj, Stl };

// The format a file name asks for, from its extension (.ply, .obj, .stl, in
// any case). Throws std::invalid_argument naming the path.
MeshFormat mesh_format_of(const std::filesystem::path& path);

// A mesh written to `path` as it is made. The output is opened at once (an
// unwritable path throws codegen::OutputError before any work is done) and
// becomes final only at commit(); destroyed before that, it leaves no file.
// Write failures throw codegen::OutputError; a vertex id not given yet, or a
// line of fewer than two vertices, throws std::invalid_argument.
class MeshFile final : public MeshSink {
 public:
  MeshFile(const std::filesystem::path& path, MeshFormat format);
  ~MeshFile() override;
  MeshFile(const MeshFile&) = delete;
  MeshFile& operator=(const MeshFile&) = delete;

  void vertex(const MeshVertex& v) override;
  void triangle(const std::array<std::uint32_t, 3>& v) override;
  // A polyline of n vertices is n - 1 edges, each of `kind`.
  void line(std::span<const std::uint32_t> v, MeshEdgeKind kind) override;
  void point(std::uint32_t v) override;

  // Writes what is left (the PLY header and sections, the STL count) and
  // makes the file final. Once only; nothing may be given after.
  void commit();

  // The vertices given (STL has no vertex records: it keeps them for its
  // triangles), the triangles, and the line segments written (PLY edge
  // records, OBJ l segments).
  std::uint64_t vertices() const { return vertices_; }
  std::uint64_t triangles() const { return triangles_; }
  std::uint64_t edges() const { return edges_; }
  // What the format cannot hold (STL: lines and isolated points), by calls.
  std::uint64_t dropped_lines() const { return dropped_lines_; }
  std::uint64_t dropped_points() const { return dropped_points_; }

  class Encoder;  // one for each format (mesh_files.cpp)

 private:
  void check_id(std::uint32_t id) const;
  void check_open() const;

  codegen::OutputFile out_;
  std::unique_ptr<Encoder> encoder_;
  std::uint64_t vertices_ = 0, triangles_ = 0, edges_ = 0;
  std::uint64_t dropped_lines_ = 0, dropped_points_ = 0;
  bool committed_ = false;
};

}  // namespace isocloud::runtime
