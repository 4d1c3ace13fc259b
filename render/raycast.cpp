#include "isocloud/render/raycast.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include <glm/geometric.hpp>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace isocloud::render {

std::array<double, 2> ray_in_box(const Ray& ray, const runtime::Box& box) {
  double near = 0, far = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < 3; ++k) {
    if (!(box.lo[k] <= box.hi[k])) return {1, 0};  // an empty box (a clip box beside the engine's)
  }
  for (int a = 0; a < 3; ++a) {
    const double o = ray.origin[a], d = ray.direction[a];
    if (d == 0) {
      if (o < box.lo[static_cast<std::size_t>(a)] || o > box.hi[static_cast<std::size_t>(a)]) return {1, 0};
      continue;
    }
    double t0 = (box.lo[static_cast<std::size_t>(a)] - o) / d, t1 = (box.hi[static_cast<std::size_t>(a)] - o) / d;
    if (t0 > t1) std::swap(t0, t1);
    near = std::max(near, t0);
    far = std::min(far, t1);
  }
  return {near, far};
}

namespace {

constexpr int tile_side = 16;

// The nearest root along one pixel's ray, as a cloud point, and its distance along the view direction.
struct PixelHit {
  runtime::CloudPoint point;
  float depth;
};

std::optional<PixelHit> cast_one(const RayCasting& casting, const Camera& camera, const Ray& ray, RootWork& work) {
  const auto [near, far] = ray_in_box(ray, casting.box);
  if (!(near <= far)) return std::nullopt;
  const glm::dvec3 entry = ray.origin + near * ray.direction;
  double length = far - near;
  std::optional<Root> nearest;
  std::size_t object = 0;
  for (std::size_t k = 0; k < casting.surfaces.size(); ++k) {
    const std::optional<Root> root = first_root(*casting.surfaces[k], entry, ray.direction, length, casting.search, work);
    if (!root) continue;
    nearest = root;
    object = k;
    length = root->s;  // the next surfaces need only be searched up to it
  }
  if (!nearest) return std::nullopt;
  const glm::dvec3 p = entry + nearest->s * ray.direction;
  const double g = glm::length(nearest->gradient);
  runtime::CloudPoint point{};
  for (int a = 0; a < 3; ++a) point.position[a] = static_cast<float>(p[a]);
  const bool singular = !(g > 0) || !std::isfinite(g);
  for (int a = 0; a < 3; ++a) point.normal[a] = singular ? 0.0F : static_cast<float>(nearest->gradient[a] / g);
  point.flags = static_cast<std::uint8_t>((nearest->sign_change ? runtime::SignChange : runtime::Quandary) |
                                          (singular ? runtime::Singular : 0));
  point.depth = static_cast<std::uint8_t>(casting.hit_depth);
  point.kind = runtime::ObjectKind::Surface;
  point.object = static_cast<std::uint8_t>(object);
  return PixelHit{point, static_cast<float>(glm::dot(p - camera.eye(), camera.forward()))};
}

}  // namespace

RayStats cast_rays(const RayCasting& casting, const Camera& camera, FrameBuffer& frame, runtime::PointList& hits) {
  frame.resize(camera.width(), camera.height());
  Plane<runtime::CloudPoint> found(frame.size());  // each hit at its pixel, for `hits` in pixel order
  const int tiles_x = (camera.width() + tile_side - 1) / tile_side, tiles_y = (camera.height() + tile_side - 1) / tile_side;
  const int tiles = tiles_x * tiles_y;
  tbb::enumerable_thread_specific<RootWork> work;
  int done = 0;  // tiles finished, counted under `reporting`
  std::atomic<bool> cancelled{false};
  std::mutex reporting;
  tbb::parallel_for(0, tiles, [&](int tile) {
    if (cancelled || (casting.cancel && casting.cancel->load())) {
      cancelled = true;
      return;
    }
    RootWork& mine = work.local();
    const int x0 = tile % tiles_x * tile_side, y0 = tile / tiles_x * tile_side;
    for (int y = y0; y < std::min(y0 + tile_side, camera.height()); ++y) {
      for (int x = x0; x < std::min(x0 + tile_side, camera.width()); ++x) {
        const std::size_t i = frame.index(x, y);
        frame.clear(i);
        const std::optional<PixelHit> hit = cast_one(casting, camera, camera.ray(x + 0.5, y + 0.5), mine);
        if (!hit) continue;
        found[i] = hit->point;
        frame.set(i, static_cast<std::uint32_t>(i), hit->depth);
      }
    }
    if (casting.progress) {
      std::lock_guard lock(reporting);  // the count read under the lock, so progress never steps back
      casting.progress(static_cast<double>(++done) / tiles);
    }
  });
  RayStats stats;
  stats.rays = frame.size();
  stats.cancelled = cancelled;
  for (const RootWork& w : work) stats.work += w;
  hits.clear();
  if (stats.cancelled) return stats;  // the tiles not cast hold nothing to collect
  // The hits in pixel order, each pixel's source renumbered to its hit.
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (frame.empty_at(i)) continue;
    hits.push_back(found[i]);
    frame.set(i, static_cast<std::uint32_t>(hits.size() - 1), frame.depth(i));
  }
  stats.hits = hits.size();
  return stats;
}

}  // namespace isocloud::render
