// runtime::MeshFile, the mesh writers (PLY, OBJ, STL): a small mesh of each
// kind of thing a mesher gives, written and read back by parsers of the
// test's own, which know the formats but not the writer's code.
#include <doctest/doctest.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "isocloud/codegen/output_file.h"
#include "isocloud/runtime/mesh_files.h"
#include "support/program.h"

using isocloud::codegen::OutputError;
using isocloud::runtime::mesh_format_of;
using isocloud::runtime::MeshBuffer;
using isocloud::runtime::MeshEdgeKind;
using isocloud::runtime::MeshFile;
using isocloud::runtime::MeshFormat;
using isocloud::runtime::MeshVertex;
using isocloud::runtime::MeshVertexFlag;
using isocloud::testing::read_file;
using isocloud::testing::TempFolder;
namespace fs = std::filesystem;

namespace {

using Triangle = std::array<std::uint32_t, 3>;

// The corner tetrahedron (0, x, y, z), wound outward, with vertex normals
// away from its centre; a polyline of three vertices beside it; a crossing
// edge along one of its edges; an isolated point. Given interleaved, as a
// mesher gives them slab by slab, so that a writer must put sections in order.
struct Sample {
  std::vector<MeshVertex> vertices;
  std::vector<Triangle> triangles{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::vector<std::uint32_t> polyline{4, 5, 6};
  std::array<std::uint32_t, 2> crossing{1, 2};
  std::uint32_t point = 7;

  Sample() {
    const std::array<std::array<float, 3>, 4> corners{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    for (const auto& p : corners) {
      std::array<float, 3> n{};
      float length = 0;
      for (int i = 0; i < 3; ++i) length += (p[i] - 0.25f) * (p[i] - 0.25f);
      for (int i = 0; i < 3; ++i) n[i] = (p[i] - 0.25f) / std::sqrt(length);
      vertices.push_back({p, n, 0});
    }
    vertices[1].flags = MeshVertexFlag::OnSingularity;  // the crossing edge's ends
    vertices[2].flags = MeshVertexFlag::OnSingularity;
    vertices[1].normal = vertices[2].normal = {0, 0, 0};
    for (const float x : {2.0f, 2.5f, 3.125f}) vertices.push_back({{x, -1.0f / 3, 1e-7f}, {0, 0, 0}, MeshVertexFlag::OnLine});
    vertices.push_back({{-2, 0.1f, 12345.678f}, {0, 0, 1}, MeshVertexFlag::IsolatedPoint});
  }

  void give(isocloud::runtime::MeshSink& sink) const {
    for (int i = 0; i < 4; ++i) sink.vertex(vertices[i]);
    sink.triangle(triangles[0]);
    sink.triangle(triangles[1]);
    for (int i = 4; i < 7; ++i) sink.vertex(vertices[i]);
    sink.line(polyline, MeshEdgeKind::Line);
    sink.triangle(triangles[2]);
    sink.line(crossing, MeshEdgeKind::Crossing);
    sink.vertex(vertices[7]);
    sink.point(point);
    sink.triangle(triangles[3]);
  }
};

// Little-endian values read from a byte string at a moving offset (a read
// past its end throws, which fails the test).
struct Bytes {
  const std::string& data;
  std::size_t at = 0;
  template <class T>
  T next() {
    if (at + sizeof(T) > data.size()) throw std::out_of_range("read past the end of the file");
    T value;
    std::memcpy(&value, data.data() + at, sizeof value);
    at += sizeof value;
    return value;
  }
  std::array<float, 3> three() { return {next<float>(), next<float>(), next<float>()}; }
};

// --- PLY ---------------------------------------------------------------------

struct Ply {
  std::string header;
  std::vector<MeshVertex> vertices;
  std::vector<Triangle> faces;
  struct Edge {
    std::int32_t a, b;
    std::uint8_t kind;
  };
  std::vector<Edge> edges;
};

// The counts from "element NAME N" lines, then records laid out as the
// header's properties say (checked whole against the layout expected).
Ply read_ply(const std::string& data) {
  Ply ply;
  const std::size_t end = data.find("end_header\n");
  REQUIRE(end != std::string::npos);
  ply.header = data.substr(0, end + 11);
  std::istringstream lines(ply.header);
  std::size_t counts[3] = {};
  for (std::string word, name; lines >> word;)
    if (word == "element") {
      std::size_t n = 0;
      lines >> name >> n;
      counts[name == "vertex" ? 0 : name == "face" ? 1 : 2] = n;
    }
  Bytes bytes{data, end + 11};
  for (std::size_t i = 0; i < counts[0]; ++i) {
    MeshVertex v{};
    v.position = bytes.three();
    v.normal = bytes.three();
    v.flags = bytes.next<std::uint8_t>();
    ply.vertices.push_back(v);
  }
  std::size_t not_three = 0;
  for (std::size_t i = 0; i < counts[1]; ++i) {
    not_three += bytes.next<std::uint8_t>() != 3;
    Triangle t{};
    for (auto& id : t) id = static_cast<std::uint32_t>(bytes.next<std::int32_t>());
    ply.faces.push_back(t);
  }
  CHECK(not_three == 0);
  for (std::size_t i = 0; i < counts[2]; ++i) {
    const auto a = bytes.next<std::int32_t>();
    const auto b = bytes.next<std::int32_t>();
    ply.edges.push_back({a, b, bytes.next<std::uint8_t>()});
  }
  CHECK(bytes.at == data.size());
  return ply;
}

std::string ply_header(int vertices, int faces, int edges) {
  return "ply\nformat binary_little_endian 1.0\ncomment isocloud mesh\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
         "property float nz\nproperty uchar flags\nelement face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nelement edge " + std::to_string(edges) +
         "\nproperty int vertex1\nproperty int vertex2\nproperty uchar kind\nend_header\n";
}

// --- OBJ ---------------------------------------------------------------------

struct Obj {
  std::vector<std::string> lines;  // every line, in order
  std::vector<std::array<float, 3>> v, vn;
  std::vector<std::array<std::string, 3>> f;  // "a//b" as written
  struct Line {
    std::string group;
    std::vector<long> ids;
  };
  std::vector<Line> l;
  std::vector<long> p;
};

float parse_float(const std::string& word) {
  float x = 0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), x);
  if (error != std::errc{} || end != word.data() + word.size()) throw std::invalid_argument("not a float: " + word);
  return x;
}

Obj read_obj(const std::string& text) {
  Obj obj;
  std::vector<std::string> overlong;  // lines with more words than their kind has
  std::istringstream in(text);
  std::string group;
  for (std::string line; std::getline(in, line);) {
    obj.lines.push_back(line);
    std::istringstream words(line);
    std::string kind, a, b, c;
    words >> kind;
    if (kind == "v" || kind == "vn") {
      words >> a >> b >> c;
      (kind == "v" ? obj.v : obj.vn).push_back({parse_float(a), parse_float(b), parse_float(c)});
    } else if (kind == "f") {
      words >> a >> b >> c;
      obj.f.push_back({a, b, c});
    } else if (kind == "l") {
      Obj::Line l{group, {}};
      for (long id; words >> id;) l.ids.push_back(id);
      obj.l.push_back(l);
    } else if (kind == "p") {
      long id = 0;
      words >> id;
      obj.p.push_back(id);
    } else if (kind == "g") {
      words >> group;
    }
    std::string extra;
    if (kind != "#" && kind != "l" && words >> extra) overlong.push_back(line);
  }
  CHECK(overlong.empty());
  return obj;
}

// --- STL ---------------------------------------------------------------------

struct Facet {
  std::array<float, 3> normal;
  std::array<std::array<float, 3>, 3> corners;
  std::uint16_t attributes;
};

std::vector<Facet> read_stl(const std::string& data, std::string* header = nullptr) {
  REQUIRE(data.size() >= 84);
  if (header) *header = data.substr(0, 80);
  Bytes bytes{data, 80};
  const auto count = bytes.next<std::uint32_t>();
  REQUIRE(data.size() == 84 + 50 * std::size_t{count});
  std::vector<Facet> facets;
  for (std::uint32_t i = 0; i < count; ++i) {
    Facet f{};
    f.normal = bytes.three();
    for (auto& corner : f.corners) corner = bytes.three();
    f.attributes = bytes.next<std::uint16_t>();
    facets.push_back(f);
  }
  return facets;
}

void check_close(const std::array<float, 3>& a, const std::array<float, 3>& b) {
  for (int i = 0; i < 3; ++i) CHECK(a[i] == doctest::Approx(b[i]).epsilon(1e-6));
}

}  // namespace

TEST_CASE("a mesh file's format is its extension's, in any case, and another extension or none is refused") {
  CHECK(mesh_format_of("a/b/mesh.ply") == MeshFormat::Ply);
  CHECK(mesh_format_of("MESH.PLY") == MeshFormat::Ply);
  CHECK(mesh_format_of("mesh.Obj") == MeshFormat::Obj);
  CHECK(mesh_format_of("x.y.stl") == MeshFormat::Stl);
  CHECK_THROWS_WITH_AS(mesh_format_of("out.xyz"), "unknown mesh format '.xyz' in 'out.xyz': use .ply, .obj or .stl",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(mesh_format_of("out"), "'out' has no extension to tell its mesh format: use .ply, .obj or .stl",
                       std::invalid_argument);
  CHECK_THROWS_AS(mesh_format_of("dir.ply/"), std::invalid_argument);
}

TEST_CASE("a PLY mesh file holds the vertices, faces and edges in sections, whatever order they were given in") {
  TempFolder dir("mesh-file-ply");
  const fs::path path = dir.path / "mesh.ply";
  MeshFile file(path, MeshFormat::Ply);
  const Sample sample;
  sample.give(file);
  CHECK(!fs::exists(path));  // not until the commit
  file.commit();
  CHECK(file.vertices() == 8);
  CHECK(file.triangles() == 4);
  CHECK(file.edges() == 3);
  CHECK(file.dropped_lines() == 0);
  CHECK(file.dropped_points() == 0);

  const Ply ply = read_ply(read_file(path));
  CHECK(ply.header == ply_header(8, 4, 3));
  REQUIRE(ply.vertices.size() == sample.vertices.size());
  for (std::size_t i = 0; i < ply.vertices.size(); ++i) {
    CAPTURE(i);
    CHECK(ply.vertices[i].position == sample.vertices[i].position);
    CHECK(ply.vertices[i].normal == sample.vertices[i].normal);
    CHECK(ply.vertices[i].flags == sample.vertices[i].flags);
  }
  CHECK(ply.faces == sample.triangles);
  REQUIRE(ply.edges.size() == 3);
  // The polyline 4-5-6 as two segments of kind 0, then the crossing edge, kind 1.
  CHECK((ply.edges[0].a == 4 && ply.edges[0].b == 5 && ply.edges[0].kind == 0));
  CHECK((ply.edges[1].a == 5 && ply.edges[1].b == 6 && ply.edges[1].kind == 0));
  CHECK((ply.edges[2].a == 1 && ply.edges[2].b == 2 && ply.edges[2].kind == 1));
  CHECK(fs::directory_iterator(dir.path)->path() == path);  // and no temporary beside it
}

TEST_CASE("a PLY mesh file with no edges, or nothing at all, still has every element in its header") {
  TempFolder dir("mesh-file-ply-empty");
  {
    MeshFile file(dir.path / "empty.ply", MeshFormat::Ply);
    file.commit();
  }
  CHECK(read_file(dir.path / "empty.ply") == ply_header(0, 0, 0));
  MeshFile file(dir.path / "surface.ply", MeshFormat::Ply);
  const Sample sample;
  for (int i = 0; i < 4; ++i) file.vertex(sample.vertices[i]);
  for (const Triangle& t : sample.triangles) file.triangle(t);
  file.commit();
  const Ply ply = read_ply(read_file(dir.path / "surface.ply"));
  CHECK(ply.header == ply_header(4, 4, 0));
  CHECK(ply.faces == sample.triangles);
}

TEST_CASE("an OBJ mesh file names vertices from 1 with their normals, and writes lines, crossing edges and points") {
  TempFolder dir("mesh-file-obj");
  const fs::path path = dir.path / "mesh.obj";
  MeshFile file(path, MeshFormat::Obj);
  const Sample sample;
  sample.give(file);
  file.commit();
  CHECK(file.vertices() == 8);
  CHECK(file.triangles() == 4);
  CHECK(file.edges() == 3);

  const Obj obj = read_obj(read_file(path));
  REQUIRE(!obj.lines.empty());
  CHECK(obj.lines.front() == "# isocloud mesh");
  REQUIRE(obj.v.size() == 8);
  REQUIRE(obj.vn.size() == 8);
  for (std::size_t i = 0; i < 8; ++i) {
    CAPTURE(i);
    CHECK(obj.v[i] == sample.vertices[i].position);  // shortest text, read back exactly
    CHECK(obj.vn[i] == sample.vertices[i].normal);
  }
  REQUIRE(obj.f.size() == 4);
  for (std::size_t i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) {
      const std::string id = std::to_string(sample.triangles[i][k] + 1);
      CHECK(obj.f[i][k] == id + "//" + id);
    }
  REQUIRE(obj.l.size() == 2);
  CHECK(obj.l[0].ids == std::vector<long>{5, 6, 7});
  CHECK(obj.l[0].group == "lines");
  CHECK(obj.l[1].ids == std::vector<long>{2, 3});
  CHECK(obj.l[1].group == "crossing_edges");
  CHECK(obj.p == std::vector<long>{8});
  // Each element names only vertices before it; each kind is a group of its
  // own (Open3D reads no faces from a group with lines in it), named where
  // the kind changes.
  std::size_t vertices = 0;
  std::vector<std::string> groups;
  for (const std::string& line : obj.lines) {
    if (line.starts_with("v ")) ++vertices;
    if (line.starts_with("g ")) groups.push_back(line);
    if (line.starts_with("f ") || line.starts_with("l ") || line.starts_with("p ")) {
      std::istringstream words(line.substr(2));
      for (std::string word; words >> word;) CHECK(std::stoul(word) <= vertices);
    }
  }
  CHECK(groups == std::vector<std::string>{"g surface", "g lines", "g surface", "g crossing_edges", "g points", "g surface"});
}

TEST_CASE("a binary STL mesh file holds the triangles with unit facet normals and drops lines and points") {
  TempFolder dir("mesh-file-stl");
  const fs::path path = dir.path / "mesh.stl";
  MeshFile file(path, MeshFormat::Stl);
  const Sample sample;
  sample.give(file);
  file.commit();
  CHECK(file.triangles() == 4);
  CHECK(file.edges() == 0);
  CHECK(file.dropped_lines() == 2);
  CHECK(file.dropped_points() == 1);

  std::string header;
  const std::vector<Facet> facets = read_stl(read_file(path), &header);
  CHECK(header.starts_with("isocloud mesh"));
  CHECK(!header.starts_with("solid"));
  REQUIRE(facets.size() == 4);
  const float third = 1 / std::sqrt(3.0f);
  const std::array<std::array<float, 3>, 4> normals{{{0, 0, -1}, {0, -1, 0}, {-1, 0, 0}, {third, third, third}}};
  for (std::size_t i = 0; i < 4; ++i) {
    CAPTURE(i);
    check_close(facets[i].normal, normals[i]);
    for (int k = 0; k < 3; ++k) CHECK(facets[i].corners[k] == sample.vertices[sample.triangles[i][k]].position);
    CHECK(facets[i].attributes == 0);
  }
}

TEST_CASE("an STL facet of no area gets a zero normal") {
  TempFolder dir("mesh-file-stl-degenerate");
  MeshFile file(dir.path / "flat.stl", MeshFormat::Stl);
  for (const float x : {0.0f, 1.0f, 2.0f}) file.vertex({{x, x, 0}, {0, 0, 0}, 0});
  file.triangle({0, 1, 2});
  file.triangle({0, 0, 1});
  file.commit();
  const std::vector<Facet> facets = read_stl(read_file(dir.path / "flat.stl"));
  REQUIRE(facets.size() == 2);
  for (const Facet& f : facets) CHECK(f.normal == std::array<float, 3>{0, 0, 0});
}

TEST_CASE("a mesh file into a folder that does not exist fails when made, and leaves no file") {
  TempFolder dir("mesh-file-unwritable");
  for (const MeshFormat format : {MeshFormat::Ply, MeshFormat::Obj, MeshFormat::Stl}) {
    CHECK_THROWS_AS(MeshFile(dir.path / "missing" / "mesh.ply", format), OutputError);
    CHECK(!fs::exists(dir.path / "missing"));
  }
  CHECK(fs::is_empty(dir.path));
}

TEST_CASE("a mesh file never committed leaves no file and no temporary, and does not replace an old one") {
  TempFolder dir("mesh-file-uncommitted");
  for (const MeshFormat format : {MeshFormat::Ply, MeshFormat::Obj, MeshFormat::Stl}) {
    MeshFile file(dir.path / "mesh", format);
    Sample().give(file);
  }
  CHECK(fs::is_empty(dir.path));
  isocloud::codegen::write_output(dir.path / "old.ply", "old");
  {
    MeshFile file(dir.path / "old.ply", MeshFormat::Ply);
    Sample().give(file);
  }
  CHECK(read_file(dir.path / "old.ply") == "old");
  CHECK(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()) == 1);
}

TEST_CASE("a mesh file refuses a vertex id not given yet, a line of one vertex, and anything after its commit") {
  TempFolder dir("mesh-file-contract");
  for (const MeshFormat format : {MeshFormat::Ply, MeshFormat::Obj, MeshFormat::Stl}) {
    MeshFile file(dir.path / "mesh", format);
    file.vertex({{0, 0, 0}, {0, 0, 1}, 0});
    file.vertex({{1, 0, 0}, {0, 0, 1}, 0});
    CHECK_THROWS_AS(file.triangle({0, 1, 2}), std::invalid_argument);
    CHECK_THROWS_AS(file.point(2), std::invalid_argument);
    const std::uint32_t one[] = {0};
    CHECK_THROWS_AS(file.line(one, MeshEdgeKind::Line), std::invalid_argument);
    const std::uint32_t past[] = {0, 5};
    CHECK_THROWS_AS(file.line(past, MeshEdgeKind::Crossing), std::invalid_argument);
    file.commit();
    CHECK_THROWS_AS(file.vertex({{0, 0, 0}, {0, 0, 1}, 0}), std::logic_error);
    CHECK_THROWS_AS(file.commit(), std::logic_error);
  }
}

TEST_CASE("a mesh file writes the same mesh as a buffer holds, for a mesh of many slabs") {
  // Enough records that the spools and the OBJ text pass their block sizes.
  TempFolder dir("mesh-file-large");
  MeshBuffer buffer;
  MeshFile ply(dir.path / "large.ply", MeshFormat::Ply);
  MeshFile obj(dir.path / "large.obj", MeshFormat::Obj);
  constexpr std::uint32_t n = 30000;
  for (std::uint32_t i = 0; i < n; ++i) {
    const MeshVertex v{{static_cast<float>(i) * 0.001f, std::sin(static_cast<float>(i)), 1.0f / static_cast<float>(i + 1)},
                       {0, 1, 0}, static_cast<std::uint8_t>(i % 16)};
    for (isocloud::runtime::MeshSink* sink : std::initializer_list<isocloud::runtime::MeshSink*>{&buffer, &ply, &obj}) {
      sink->vertex(v);
      if (i >= 2) sink->triangle({i - 2, i - 1, i});
      if (i % 7 == 6) {
        const std::uint32_t chain[] = {i - 3, i - 2, i - 1};
        sink->line(chain, i % 2 ? MeshEdgeKind::Crossing : MeshEdgeKind::Line);
      }
    }
  }
  ply.commit();
  obj.commit();
  const Ply read = read_ply(read_file(dir.path / "large.ply"));
  REQUIRE(read.vertices.size() == n);
  CHECK(read.faces == buffer.triangles);
  std::size_t e = 0;
  for (const MeshBuffer::Line& line : buffer.lines)
    for (std::size_t k = 1; k < line.vertices.size(); ++k, ++e) {
      REQUIRE(e < read.edges.size());
      CHECK(read.edges[e].a == static_cast<std::int32_t>(line.vertices[k - 1]));
      CHECK(read.edges[e].b == static_cast<std::int32_t>(line.vertices[k]));
      CHECK(read.edges[e].kind == static_cast<std::uint8_t>(line.kind));
    }
  CHECK(e == read.edges.size());
  std::uint32_t ply_differ = 0, obj_differ = 0;
  for (std::uint32_t i = 0; i < n; ++i)
    ply_differ += read.vertices[i].position != buffer.vertices[i].position || read.vertices[i].flags != buffer.vertices[i].flags;
  CHECK(ply_differ == 0);
  const Obj text = read_obj(read_file(dir.path / "large.obj"));
  REQUIRE(text.v.size() == n);
  for (std::uint32_t i = 0; i < n; ++i) obj_differ += text.v[i] != buffer.vertices[i].position;
  CHECK(obj_differ == 0);
  CHECK(text.f.size() == buffer.triangles.size());
  CHECK(text.l.size() == buffer.lines.size());
}
