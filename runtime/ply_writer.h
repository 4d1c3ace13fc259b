// Point clouds as PLY files (binary little-endian or ASCII) with float x, y,
// z, nx, ny, nz and uchar flags, depth, kind and object, as MeshLab,
// CloudCompare and Open3D read them; with a colour field, a float field too.
#pragma once

#include <filesystem>
#include <string>
#include <span>

#include "isocloud/runtime/engine.h"

namespace isocloud::runtime {

// Writes the PLY to `path`, an output as codegen/output_file.h takes it ("-"
// is standard output; a file appears whole or not at all). Throws
// std::runtime_error naming the path.
// `field`: empty, or one value per point.
void write_ply(std::span<const CloudPoint> points, const std::filesystem::path& path, bool ascii,
               std::span<const float> field = {});
// The same binary PLY in memory, as the viewer's server answers it.
std::string ply_bytes(std::span<const CloudPoint> points, std::span<const float> field = {});

}  // namespace isocloud::runtime
