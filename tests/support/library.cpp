#include "library.h"

#include <stdexcept>

#include "isocloud/parser/surface_file.h"

namespace isocloud::testing {

parser::SurfaceLibrary source_library() { return parser::SurfaceLibrary({ISOCLOUD_SOURCE_SURFACES}); }

LoadedSurface load_surface(ir::Graph& graph, const std::string& name) {
  const auto file = source_library().find(name);
  if (!file) throw std::runtime_error("no surface " + name);
  LoadedSurface loaded{parser::read_surface_file(*file), 0};
  loaded.root = parser::build(loaded.surface, graph, {});
  return loaded;
}

}  // namespace isocloud::testing
