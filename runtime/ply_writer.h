// Point clouds as PLY files (binary little-endian or ASCII) with float x, y,
// z, nx, ny, nz and a uchar flags property, as MeshLab, CloudCompare and
// Open3D read them.
#pragma once

#include <filesystem>
#include <span>

#include "isocloud/runtime/engine.h"

namespace isocloud::runtime {

// Writes the file whole or not at all (a temporary beside it is renamed).
// Throws std::runtime_error naming the path.
void write_ply(std::span<const CloudPoint> points, const std::filesystem::path& path, bool ascii);

}  // namespace isocloud::runtime
