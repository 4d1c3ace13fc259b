// Interval ray casting into a frame buffer: each pixel's ray cut to the box
// and searched for its first root on each surface (ray_roots.h), the nearest
// drawn. It fills the same frame buffer as splatting, so the same shading,
// contours and antialiasing apply (renderer.h's FrameSource).
#pragma once

#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "isocloud/codegen/evaluator.h"
#include "isocloud/render/camera.h"
#include "isocloud/render/frame_buffer.h"
#include "isocloud/render/ray_roots.h"
#include "isocloud/runtime/engine.h"

namespace isocloud::render {

struct RayCasting {
  // Object i's evaluator (point, gradient and ray kernels).
  std::vector<std::shared_ptr<const codegen::Evaluator>> surfaces;
  runtime::Box box;  // rays are cut to it
  RootSearch search;
  int hit_depth = 9;  // the depth the hits stand for: a hit's node side is the box's over 2^hit_depth
  const std::atomic<bool>* cancel = nullptr;  // polled between tiles; when set the cast stops
  std::function<void(double)> progress;       // the fraction done, from one thread at a time
};

struct RayStats {
  std::size_t rays = 0, hits = 0;
  RootWork work;  // summed over every ray and surface
  bool cancelled = false;

  RayStats& operator+=(const RayStats& other) {
    rays += other.rays;
    hits += other.hits;
    work += other.work;
    cancelled = cancelled || other.cancelled;
    return *this;
  }
};

// Casts the ray through the centre of every pixel of `camera` and fills
// `frame` (resized to the camera's image) with the nearest root, and `hits`
// with one cloud point per drawn pixel (frame.source indexes them, in pixel
// order): kind Surface, object the surface's index, depth hit_depth, the
// unit gradient as normal (flagged Singular where it vanishes), SignChange
// or Quandary as the root was bracketed or not. Tiles of pixels run in
// parallel on the calling task arena's threads. When cancelled,
// RayStats::cancelled is set, `hits` is empty and the frame is not to be used.
RayStats cast_rays(const RayCasting& casting, const Camera& camera, FrameBuffer& frame, runtime::PointList& hits);

// The part [near, far] of the ray inside the box with near >= 0; empty
// (near > far) where it misses.
std::array<double, 2> ray_in_box(const Ray& ray, const runtime::Box& box);

}  // namespace isocloud::render
