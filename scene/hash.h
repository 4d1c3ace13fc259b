// Hashes of the scene values, so that they can key unordered containers
// (std::hash is specialised for Scene, Run and View).
#pragma once

#include <cstddef>
#include <functional>

#include "isocloud/scene/run.h"
#include "isocloud/scene/scene.h"
#include "isocloud/scene/view.h"

namespace isocloud::scene {

std::size_t hash_value(const SurfaceSource& source);
std::size_t hash_value(const Scene& scene);
std::size_t hash_value(const Run& run);
std::size_t hash_value(const View& view);

}  // namespace isocloud::scene

template <>
struct std::hash<isocloud::scene::SurfaceSource> {
  std::size_t operator()(const isocloud::scene::SurfaceSource& s) const { return isocloud::scene::hash_value(s); }
};
template <>
struct std::hash<isocloud::scene::Scene> {
  std::size_t operator()(const isocloud::scene::Scene& s) const { return isocloud::scene::hash_value(s); }
};
template <>
struct std::hash<isocloud::scene::Run> {
  std::size_t operator()(const isocloud::scene::Run& r) const { return isocloud::scene::hash_value(r); }
};
template <>
struct std::hash<isocloud::scene::View> {
  std::size_t operator()(const isocloud::scene::View& v) const { return isocloud::scene::hash_value(v); }
};
