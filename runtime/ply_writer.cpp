#include "isocloud/runtime/ply_writer.h"

#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <ostream>
#include <stdexcept>

namespace isocloud::runtime {

namespace fs = std::filesystem;

static_assert(offsetof(CloudPoint, object) == offsetof(CloudPoint, flags) + 3, "flags, depth, kind, object are written as 4 bytes");
static_assert(std::endian::native == std::endian::little, "binary PLY output assumes a little-endian host");

namespace {

void write_header(std::ostream& out, std::size_t count, bool ascii, bool with_field) {
  out << "ply\nformat " << (ascii ? "ascii" : "binary_little_endian") << " 1.0\n"
      << "comment isocloud point cloud; flags: 1 sign change, 2 quandary node kept, 4 singular\n"
      << "comment depth: the plot depth of the point's node; kind: 0 surface, 1 curve, 2 contour; object: its index\n"
      << (with_field ? "comment field: the colour field's value at the point (nan where it has none)\n" : "")
      << "element vertex " << count << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property float nx\nproperty float ny\nproperty float nz\n"
      << "property uchar flags\nproperty uchar depth\nproperty uchar kind\nproperty uchar object\n"
      << (with_field ? "property float field\n" : "") << "end_header\n";
}

}  // namespace

void write_ply(std::ostream& out, std::span<const CloudPoint> points, bool ascii, std::span<const float> field) {
  if (!field.empty() && field.size() != points.size()) throw std::invalid_argument("a field value is needed for every point");
  write_header(out, points.size(), ascii, !field.empty());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const CloudPoint& p = points[i];
    if (ascii) {
      out << p.position[0] << ' ' << p.position[1] << ' ' << p.position[2] << ' ' << p.normal[0] << ' '
          << p.normal[1] << ' ' << p.normal[2] << ' ' << static_cast<int>(p.flags) << ' ' << static_cast<int>(p.depth) << ' '
          << static_cast<int>(p.kind) << ' ' << static_cast<int>(p.object);
      if (!field.empty()) out << ' ' << field[i];
      out << '\n';
    } else {
      out.write(reinterpret_cast<const char*>(p.position), sizeof p.position);
      out.write(reinterpret_cast<const char*>(p.normal), sizeof p.normal);
      out.write(reinterpret_cast<const char*>(&p.flags), 4);  // flags, depth, kind, object
      if (!field.empty()) out.write(reinterpret_cast<const char*>(&field[i]), sizeof(float));
    }
  }
}

void write_ply(std::span<const CloudPoint> points, const fs::path& path, bool ascii, std::span<const float> field) {
  const fs::path temporary = path.parent_path() / ("." + path.filename().string() + ".tmp" + std::to_string(getpid()));
  std::ofstream out(temporary, std::ios::binary);
  if (out) {
    out.precision(9);
    write_ply(out, points, ascii, field);
    out.close();
  }
  std::error_code error;
  if (!out || (fs::rename(temporary, path, error), error)) {
    const std::string why = error ? error.message() : std::strerror(errno);
    fs::remove(temporary, error);
    throw std::runtime_error("cannot write '" + path.string() + "': " + why);
  }
}

}  // namespace isocloud::runtime
