#include "isocloud/render/splatting.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace isocloud::render {

namespace {

using Entry = FrameBuffer::Entry;

// The nearest point wins an atomic minimum (frame_buffer.h).
void keep_nearest(Entry& pixel, Entry e) {
  std::atomic_ref<Entry> slot(pixel);
  Entry current = slot.load(std::memory_order_relaxed);
  while (e < current && !slot.compare_exchange_weak(current, e, std::memory_order_relaxed)) {
  }
}

// The first and last pixels along one axis whose centres a splat of side
// 2 half about `centre` covers (at least the one under the point), clamped
// to the image while still in doubles.
void span(double centre, double half, int size, int& first, int& last) {
  double lo = std::ceil(centre - half - 0.5), hi = std::floor(centre + half - 0.5);
  if (hi < lo) lo = hi = std::floor(centre);
  first = static_cast<int>(std::max(lo, 0.0));
  last = static_cast<int>(std::min(hi, size - 1.0));
}

// A square splat the size of the node's projected diagonal, so that
// neighbouring nodes' splats meet: no holes, and rays stay a node wide.
void splat_point(const Drawing& drawing, std::size_t i, const Camera& camera, double splat_scale, FrameBuffer& frame) {
  const float* position = drawing.points[i].position;
  const Projected p = camera.project({position[0], position[1], position[2]});
  // Behind the eye, or projected absurdly far off the image (or NaN).
  if (!(p.depth > 0) || !(std::abs(p.x) < 1e7 && std::abs(p.y) < 1e7)) return;
  // At most the image's size, however near the eye the point is.
  const double limit = std::max(camera.width(), camera.height());
  const double side = std::clamp(drawing.node_side(i) * std::sqrt(3.0) * camera.pixels_per_unit(p.depth) * splat_scale, 1.0, limit);
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  span(p.x, 0.5 * side, camera.width(), x0, x1);
  span(p.y, 0.5 * side, camera.height(), y0, y1);
  // A curve lies on the surfaces it joins, whose splats reach a node's
  // diagonal in front of it: drawn that much nearer, it stays visible.
  const double bias = drawing.points[i].kind == runtime::ObjectKind::Curve ? drawing.node_side(i) * std::sqrt(3.0) : 0;
  const Entry e = FrameBuffer::entry(static_cast<float>(std::max(p.depth - bias, 0.5 * p.depth)), static_cast<std::uint32_t>(i));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) keep_nearest(frame.nearest[frame.index(x, y)], e);
  }
}

}  // namespace

void splat(const Drawing& drawing, const Camera& camera, double splat_scale, FrameBuffer& frame) {
  frame.resize(camera.width(), camera.height());
  std::fill(frame.nearest.begin(), frame.nearest.end(), FrameBuffer::empty);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, drawing.points.size(), 16384), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (drawing.shown(i)) splat_point(drawing, i, camera, splat_scale, frame);
    }
  });
}

}  // namespace isocloud::render
