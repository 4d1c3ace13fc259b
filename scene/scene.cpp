#include "isocloud/scene/scene.h"

namespace isocloud::scene {

Scene scene_of(SurfaceSource surface) {
  Scene scene;
  scene.surfaces.push_back(std::move(surface));
  return scene;
}

}  // namespace isocloud::scene
