// The surface library of the source tree, for tests.
#pragma once

#include <string>

#include "isocloud/parser/library.h"

namespace isocloud::testing {

parser::SurfaceLibrary source_library();

struct LoadedSurface {
  parser::Surface surface;
  ir::NodeId root;
};

// Reads and builds a library surface with its default parameters.
LoadedSurface load_surface(ir::Graph& graph, const std::string& name);

}  // namespace isocloud::testing
