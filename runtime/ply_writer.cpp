#include "isocloud/runtime/ply_writer.h"

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstring>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "isocloud/codegen/output_file.h"

namespace isocloud::runtime {

namespace fs = std::filesystem;

static_assert(offsetof(CloudPoint, object) == offsetof(CloudPoint, flags) + 3, "flags, depth, kind, object are written as 4 bytes");
static_assert(std::endian::native == std::endian::little, "binary PLY output assumes a little-endian host");

namespace {

// The header is padded (in its first comment) to a multiple of 4 bytes, so
// that the float records start aligned: a reader can then use them in place
// (the viewer hands them to the GPU without copying).
void write_header(std::ostream& out, std::size_t count, bool ascii, bool with_field) {
  std::ostringstream rest;
  rest << "comment depth: the plot depth of the point's node; kind: 0 surface, 1 curve, 2 contour; object: its index\n"
       << (with_field ? "comment field: the colour field's value at the point (nan where it has none)\n" : "")
       << "element vertex " << count << "\n"
       << "property float x\nproperty float y\nproperty float z\n"
       << "property float nx\nproperty float ny\nproperty float nz\n"
       << "property uchar flags\nproperty uchar depth\nproperty uchar kind\nproperty uchar object\n"
       << (with_field ? "property float field\n" : "") << "end_header\n";
  const std::string start = std::string("ply\nformat ") + (ascii ? "ascii" : "binary_little_endian") + " 1.0\n" +
                            "comment isocloud point cloud; flags: 1 sign change, 2 quandary node kept, 4 singular";
  const std::string tail = std::move(rest).str();
  const std::size_t length = start.size() + 1 + tail.size();
  out << start << std::string((4 - length % 4) % 4, ' ') << '\n' << tail;
}

void write_ascii_records(std::ostream& out, std::span<const CloudPoint> points, std::span<const float> field) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const CloudPoint& p = points[i];
    out << p.position[0] << ' ' << p.position[1] << ' ' << p.position[2] << ' ' << p.normal[0] << ' ' << p.normal[1]
        << ' ' << p.normal[2] << ' ' << static_cast<int>(p.flags) << ' ' << static_cast<int>(p.depth) << ' '
        << static_cast<int>(p.kind) << ' ' << static_cast<int>(p.object);
    if (!field.empty()) out << ' ' << field[i];
    out << '\n';
  }
}

std::size_t record_size(std::span<const float> field) { return 28 + (field.empty() ? 0 : sizeof(float)); }

// Points [first, first + n) as binary records at `at`.
void pack_records(char* at, std::span<const CloudPoint> points, std::span<const float> field, std::size_t first, std::size_t n) {
  const std::size_t record = record_size(field);
  for (std::size_t i = first; i < first + n; ++i, at += record) {
    const CloudPoint& p = points[i];
    std::memcpy(at, p.position, 12);
    std::memcpy(at + 12, p.normal, 12);
    std::memcpy(at + 24, &p.flags, 4);  // flags, depth, kind, object
    if (!field.empty()) std::memcpy(at + 28, &field[i], sizeof(float));
  }
}

void check_field(std::span<const CloudPoint> points, std::span<const float> field) {
  if (!field.empty() && field.size() != points.size()) throw std::invalid_argument("a field value is needed for every point");
}

// The whole PLY, a block of records at a time (binary: packed, one write per
// block rather than per value, which was most of a large cloud's time).
void write_to(codegen::OutputFile& out, std::span<const CloudPoint> points, bool ascii, std::span<const float> field) {
  std::ostringstream header;
  write_header(header, points.size(), ascii, !field.empty());
  out.write(std::move(header).str());
  constexpr std::size_t block = 16384;
  std::vector<char> bytes(ascii ? 0 : block * record_size(field));
  for (std::size_t first = 0; first < points.size(); first += block) {
    const std::size_t n = std::min(block, points.size() - first);
    if (ascii) {
      std::ostringstream text;
      text.precision(9);
      write_ascii_records(text, points.subspan(first, n), field.empty() ? field : field.subspan(first, n));
      out.write(std::move(text).str());
    } else {
      pack_records(bytes.data(), points, field, first, n);
      out.write({bytes.data(), n * record_size(field)});
    }
  }
}

}  // namespace

std::string ply_bytes(std::span<const CloudPoint> points, std::span<const float> field) {
  check_field(points, field);
  std::ostringstream header;
  write_header(header, points.size(), false, !field.empty());
  std::string bytes = std::move(header).str();
  const std::size_t body = bytes.size();
  bytes.resize(body + points.size() * record_size(field));
  pack_records(bytes.data() + body, points, field, 0, points.size());
  return bytes;
}

void write_ply(std::span<const CloudPoint> points, const fs::path& path, bool ascii, std::span<const float> field) {
  check_field(points, field);
  codegen::OutputFile out(path);
  write_to(out, points, ascii, field);
  out.commit();
}

}  // namespace isocloud::runtime
