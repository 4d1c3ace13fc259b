#include "isocloud/runtime/mesh_files.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace isocloud::runtime {

namespace fs = std::filesystem;

static_assert(std::endian::native == std::endian::little, "binary PLY and STL output assumes a little-endian host");

// What a format does with what the sink is given; MeshFile checks the ids and
// counts, so an encoder only writes.
class MeshFile::Encoder {
 public:
  explicit Encoder(codegen::OutputFile& out) : out_(out) {}
  virtual ~Encoder() = default;
  Encoder(const Encoder&) = delete;
  Encoder& operator=(const Encoder&) = delete;

  virtual void vertex(const MeshVertex& v) = 0;
  virtual void triangle(const std::array<std::uint32_t, 3>& v) = 0;
  // Whether the format holds it: false, and it is dropped.
  virtual bool line(std::span<const std::uint32_t> v, MeshEdgeKind kind) = 0;
  virtual bool point(std::uint32_t v) = 0;
  // Writes what is still held back; the output is committed after.
  virtual void finish(std::uint64_t vertices, std::uint64_t triangles, std::uint64_t edges) = 0;

 protected:
  codegen::OutputFile& out_;
};

namespace {

// Values packed little-endian into a record (the host is, above).
template <class T>
char* put(char* at, const T& value) {
  std::memcpy(at, &value, sizeof value);
  return at + sizeof value;
}

// One section of an output held back until the counts before it are known:
// an anonymous temporary file (std::tmpfile), which goes away when closed or
// when the process ends, however it ends, so that nothing is left to clean.
class Spool {
 public:
  explicit Spool(const codegen::OutputFile& out) : out_(out), file_(std::tmpfile()) {
    if (!file_) fail();
    // Records are small: buffer them into large writes.
    std::setvbuf(file_.get(), nullptr, _IOFBF, 1 << 16);
  }

  void write(const char* bytes, std::size_t n) {
    if (std::fwrite(bytes, 1, n, file_.get()) != n) fail();
  }

  // Appends all that was written to `to`, a block at a time.
  void copy_to(codegen::OutputFile& to) {
    if (std::fflush(file_.get()) != 0) fail();
    std::rewind(file_.get());
    std::vector<char> block(1 << 20);
    for (std::size_t n; (n = std::fread(block.data(), 1, block.size(), file_.get())) > 0;) to.write({block.data(), n});
    if (std::ferror(file_.get())) fail();
  }

 private:
  struct Close {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };

  [[noreturn]] void fail() const { out_.fail(std::string("a temporary spool file: ") + std::strerror(errno)); }

  const codegen::OutputFile& out_;
  std::unique_ptr<std::FILE, Close> file_;
};

// PLY must give every element's count in its header and its elements in
// order, while the mesher makes vertices, faces and edges interleaved: each
// section goes to a spool and the file is put together at commit, so memory
// holds no part of the mesh.
class PlyEncoder final : public MeshFile::Encoder {
 public:
  explicit PlyEncoder(codegen::OutputFile& out) : Encoder(out), vertices_(out), faces_(out), edges_(out) {}

  void vertex(const MeshVertex& v) override {
    // Indices are PLY ints: a vertex past their range could not be named.
    if (++count_ > std::uint64_t{std::numeric_limits<std::int32_t>::max()} + 1)
      out_.fail("PLY's int indices name at most 2^31 vertices");
    char record[25];
    char* at = put(record, v.position);
    at = put(at, v.normal);
    put(at, v.flags);
    vertices_.write(record, sizeof record);
  }

  void triangle(const std::array<std::uint32_t, 3>& v) override {
    char record[13];
    char* at = put(record, std::uint8_t{3});
    for (const std::uint32_t id : v) at = put(at, static_cast<std::int32_t>(id));
    faces_.write(record, sizeof record);
  }

  bool line(std::span<const std::uint32_t> v, MeshEdgeKind kind) override {
    for (std::size_t i = 1; i < v.size(); ++i) {
      char record[9];
      char* at = put(record, static_cast<std::int32_t>(v[i - 1]));
      at = put(at, static_cast<std::int32_t>(v[i]));
      put(at, static_cast<std::uint8_t>(kind));
      edges_.write(record, sizeof record);
    }
    return true;
  }

  // An isolated point is its vertex, flagged so: nothing more to write.
  bool point(std::uint32_t) override { return true; }

  void finish(std::uint64_t vertices, std::uint64_t triangles, std::uint64_t edges) override {
    out_.write(header(vertices, triangles, edges));
    vertices_.copy_to(out_);
    faces_.copy_to(out_);
    edges_.copy_to(out_);
  }

 private:
  // The edge element is written even when empty, so that the layout is
  // fixed: Open3D 0.16 reads such a file as it reads one without the element
  // (its line set reader warns of no edges in both).
  static std::string header(std::uint64_t vertices, std::uint64_t triangles, std::uint64_t edges) {
    return "ply\nformat binary_little_endian 1.0\ncomment isocloud mesh\n"
           "element vertex " + std::to_string(vertices) + "\n"
           "property float x\nproperty float y\nproperty float z\n"
           "property float nx\nproperty float ny\nproperty float nz\n"
           "property uchar flags\n"
           "element face " + std::to_string(triangles) + "\n"
           "property list uchar int vertex_indices\n"
           "element edge " + std::to_string(edges) + "\n"
           "property int vertex1\nproperty int vertex2\nproperty uchar kind\n"
           "end_header\n";
  }

  Spool vertices_, faces_, edges_;
  std::uint64_t count_ = 0;
};

// OBJ names vertices by their order in the file, and a face or line only
// earlier ones, which the sink's order gives: it is written straight through.
class ObjEncoder final : public MeshFile::Encoder {
 public:
  explicit ObjEncoder(codegen::OutputFile& out) : Encoder(out) { text_ = "# isocloud mesh\n"; }

  void vertex(const MeshVertex& v) override {
    text_ += 'v';
    for (const float x : v.position) number(x);
    text_ += "\nvn";
    for (const float x : v.normal) number(x);
    text_ += '\n';
    flush_if_full();
  }

  void triangle(const std::array<std::uint32_t, 3>& v) override {
    enter(Group::Surface);
    text_ += 'f';
    for (const std::uint32_t id : v) {
      index(id);
      text_ += "//";
      append_integer(std::uint64_t{id} + 1);
    }
    text_ += '\n';
    flush_if_full();
  }

  bool line(std::span<const std::uint32_t> v, MeshEdgeKind kind) override {
    enter(kind == MeshEdgeKind::Crossing ? Group::Crossing : Group::Lines);
    text_ += 'l';
    for (const std::uint32_t id : v) index(id);
    text_ += '\n';
    flush_if_full();
    return true;
  }

  bool point(std::uint32_t v) override {
    enter(Group::Points);
    text_ += 'p';
    index(v);
    text_ += '\n';
    flush_if_full();
    return true;
  }

  void finish(std::uint64_t, std::uint64_t, std::uint64_t) override {
    out_.write(text_);
    text_.clear();
  }

 private:
  // Faces, polylines, crossing edges and points each in a group of their
  // own, named by a group line where the kind changes. Open3D (through
  // Assimp) reads no faces from a group that also holds lines or points, and
  // an editor can show or hide each kind.
  enum class Group { None, Surface, Lines, Crossing, Points };

  void enter(Group group) {
    static constexpr const char* names[] = {"", "g surface\n", "g lines\n", "g crossing_edges\n", "g points\n"};
    if (group == group_) return;
    group_ = group;
    text_ += names[static_cast<int>(group)];
  }

  // The shortest text that reads back as the same float.
  void number(float x) {
    char digits[32];
    const auto [end, error] = std::to_chars(digits, digits + sizeof digits, x);
    text_ += ' ';
    text_.append(digits, end);
  }

  void append_integer(std::uint64_t n) {
    char digits[24];
    const auto [end, error] = std::to_chars(digits, digits + sizeof digits, n);
    text_.append(digits, end);
  }

  // ` n`, the 1-based index OBJ names vertex `id` by.
  void index(std::uint32_t id) {
    text_ += ' ';
    append_integer(std::uint64_t{id} + 1);
  }

  // One write a block of text rather than one a line.
  void flush_if_full() {
    if (text_.size() < (1 << 16)) return;
    out_.write(text_);
    text_.clear();
  }

  std::string text_;
  Group group_ = Group::None;
};

// Binary STL: each triangle holds its vertices' positions and the count
// comes first. So the positions are kept in memory, 12 bytes a vertex (the
// one format whose memory grows with the mesh; a deque, so that growing does
// not copy them and need twice that), and the 50-byte records are spooled.
class StlEncoder final : public MeshFile::Encoder {
 public:
  explicit StlEncoder(codegen::OutputFile& out) : Encoder(out), records_(out) {}

  void vertex(const MeshVertex& v) override { positions_.push_back(v.position); }

  void triangle(const std::array<std::uint32_t, 3>& v) override {
    if (++count_ > std::numeric_limits<std::uint32_t>::max()) out_.fail("STL holds at most 2^32 - 1 triangles");
    const std::array<std::array<float, 3>, 3> corners{positions_[v[0]], positions_[v[1]], positions_[v[2]]};
    char record[50];
    char* at = put(record, facet_normal(corners));
    for (const auto& corner : corners) at = put(at, corner);
    put(at, std::uint16_t{0});  // the attribute byte count, unused
    records_.write(record, sizeof record);
  }

  bool line(std::span<const std::uint32_t>, MeshEdgeKind) override { return false; }
  bool point(std::uint32_t) override { return false; }

  void finish(std::uint64_t, std::uint64_t triangles, std::uint64_t) override {
    // Not "solid": readers take a file starting so for ASCII STL.
    char start[84] = "isocloud mesh";
    put(start + 80, static_cast<std::uint32_t>(triangles));
    out_.write({start, sizeof start});
    records_.copy_to(out_);
  }

 private:
  // The unit normal of the triangle's winding (counter-clockwise seen from
  // f > 0, so outward, as STL has it), or 0 where it has no area.
  static std::array<float, 3> facet_normal(const std::array<std::array<float, 3>, 3>& p) {
    double u[3], w[3];
    for (int i = 0; i < 3; ++i) {
      u[i] = double{p[1][i]} - p[0][i];
      w[i] = double{p[2][i]} - p[0][i];
    }
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(length > 0) || !std::isfinite(length)) return {0, 0, 0};
    return {static_cast<float>(n[0] / length), static_cast<float>(n[1] / length), static_cast<float>(n[2] / length)};
  }

  std::deque<std::array<float, 3>> positions_;
  Spool records_;
  std::uint64_t count_ = 0;
};

std::unique_ptr<MeshFile::Encoder> encoder_for(MeshFormat format, codegen::OutputFile& out) {
  switch (format) {
    case MeshFormat::Ply: return std::make_unique<PlyEncoder>(out);
    case MeshFormat::Obj: return std::make_unique<ObjEncoder>(out);
    case MeshFormat::Stl: return std::make_unique<StlEncoder>(out);
  }
  throw std::invalid_argument("unknown mesh format");
}

}  // namespace

MeshFormat mesh_format_of(const fs::path& path) {
  const std::string given = path.extension().string();
  if (given.empty())
    throw std::invalid_argument("'" + path.string() + "' has no extension to tell its mesh format: use .ply, .obj or .stl");
  std::string extension = given;
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".ply") return MeshFormat::Ply;
  if (extension == ".obj") return MeshFormat::Obj;
  if (extension == ".stl") return MeshFormat::Stl;
  throw std::invalid_argument("unknown mesh format '" + given + "' in '" + path.string() + "': use .ply, .obj or .stl");
}

MeshFile::MeshFile(const fs::path& path, MeshFormat format) : out_(path), encoder_(encoder_for(format, out_)) {}

MeshFile::~MeshFile() = default;

void MeshFile::check_open() const {
  if (committed_) throw std::logic_error("a mesh file was given more after its commit");
}

// The sink's contract (mesh.h): an id names a vertex given already. Checked
// here, once for every format, since STL would read past its positions.
void MeshFile::check_id(std::uint32_t id) const {
  if (id >= vertices_)
    throw std::invalid_argument("a mesh names vertex " + std::to_string(id) + " of " + std::to_string(vertices_));
}

void MeshFile::vertex(const MeshVertex& v) {
  check_open();
  if (vertices_ > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("a mesh has more vertices than 32-bit ids name");
  encoder_->vertex(v);
  ++vertices_;
}

void MeshFile::triangle(const std::array<std::uint32_t, 3>& v) {
  check_open();
  for (const std::uint32_t id : v) check_id(id);
  encoder_->triangle(v);
  ++triangles_;
}

void MeshFile::line(std::span<const std::uint32_t> v, MeshEdgeKind kind) {
  check_open();
  if (v.size() < 2)
    throw std::invalid_argument("a mesh line needs two vertices or more, not " + std::to_string(v.size()));
  for (const std::uint32_t id : v) check_id(id);
  if (encoder_->line(v, kind))
    edges_ += v.size() - 1;
  else
    ++dropped_lines_;
}

void MeshFile::point(std::uint32_t v) {
  check_open();
  check_id(v);
  if (!encoder_->point(v)) ++dropped_points_;
}

void MeshFile::commit() {
  check_open();
  committed_ = true;  // a failed commit is not tried again: its output is gone
  encoder_->finish(vertices_, triangles_, edges_);
  out_.commit();
}

}  // namespace isocloud::runtime
