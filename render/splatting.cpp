#include "isocloud/render/splatting.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace isocloud::render {

namespace {

// One z-buffer entry: the nearest point's depth (a positive float's bits
// order as the float does) above its index, so that the nearest point wins
// an atomic minimum whatever the order the threads splat in.
using Entry = std::uint64_t;
constexpr Entry empty_entry = std::numeric_limits<Entry>::max();

Entry entry(float depth, std::size_t index) { return static_cast<Entry>(std::bit_cast<std::uint32_t>(depth)) << 32 | index; }
float entry_depth(Entry e) { return std::bit_cast<float>(static_cast<std::uint32_t>(e >> 32)); }
std::uint32_t entry_index(Entry e) { return static_cast<std::uint32_t>(e & 0xffffffffU); }

void keep_nearest(std::atomic<Entry>& slot, Entry e) {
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

class ZBuffer {
 public:
  explicit ZBuffer(const Camera& camera) : camera_(camera), slots_(static_cast<std::size_t>(camera.width()) * static_cast<std::size_t>(camera.height())) {
    for (auto& slot : slots_) slot.store(empty_entry, std::memory_order_relaxed);
  }

  // A square splat the size of the node's projected diagonal, so that
  // neighbouring nodes' splats meet: no holes, and rays stay a node wide.
  void splat_point(const Drawing& drawing, std::size_t i, double splat_scale) {
    const float* position = drawing.points[i].position;
    const Projected p = camera_.project({position[0], position[1], position[2]});
    // Behind the eye, or projected absurdly far off the image (or NaN).
    if (!(p.depth > 0) || !(std::abs(p.x) < 1e7 && std::abs(p.y) < 1e7)) return;
    // At most the image's size, however near the eye the point is.
    const double limit = std::max(camera_.width(), camera_.height());
    const double side = std::clamp(drawing.node_side(i) * std::sqrt(3.0) * camera_.pixels_per_unit(p.depth) * splat_scale, 1.0, limit);
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    span(p.x, 0.5 * side, camera_.width(), x0, x1);
    span(p.y, 0.5 * side, camera_.height(), y0, y1);
    // A curve lies on the surfaces it joins, whose splats reach a node's
    // diagonal in front of it: drawn that much nearer, it stays visible.
    const double bias = drawing.points[i].kind == runtime::ObjectKind::Curve ? drawing.node_side(i) * std::sqrt(3.0) : 0;
    const Entry e = entry(static_cast<float>(std::max(p.depth - bias, 0.5 * p.depth)), i);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) keep_nearest(slot(x, y), e);
    }
  }

  void fill(const Drawing& drawing, FrameBuffer& frame) const {
    tbb::parallel_for(0, camera_.height(), [&](int y) {
      for (int x = 0; x < camera_.width(); ++x) {
        const std::size_t at = frame.index(x, y);
        const Entry e = slots_[at].load(std::memory_order_relaxed);
        if (e == empty_entry) {
          frame.clear(at);
        } else {
          frame.set(at, drawing.points[entry_index(e)], entry_index(e), entry_depth(e));
        }
      }
    });
  }

 private:
  std::atomic<Entry>& slot(int x, int y) { return slots_[static_cast<std::size_t>(y) * static_cast<std::size_t>(camera_.width()) + static_cast<std::size_t>(x)]; }

  const Camera& camera_;
  Plane<std::atomic<Entry>> slots_;
};

}  // namespace

void splat(const Drawing& drawing, const Camera& camera, double splat_scale, FrameBuffer& frame) {
  ZBuffer zbuffer(camera);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, drawing.points.size(), 16384), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (drawing.shown(i)) zbuffer.splat_point(drawing, i, splat_scale);
    }
  });
  frame.resize(camera.width(), camera.height());
  zbuffer.fill(drawing, frame);
}

}  // namespace isocloud::render
