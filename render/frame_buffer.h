// What one pass sees at each pixel: the nearest drawn point's depth and
// which of the pass's points it is. Producing it (splatting, or ray casting)
// is kept apart from turning it into colours (shading), so either producer
// feeds the same shading.
#pragma once

#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

#include "isocloud/runtime/large_allocator.h"

namespace isocloud::render {

// One quantity per pixel. Large pages and no zero-filling: a 1200 x 1200
// plane is megabytes, and faulting it in page by page would cost more
// than splatting.
template <class T>
using Plane = std::vector<T, runtime::LargeAllocator<T>>;

// Row by row, top row first. Each pixel holds its nearest point as one
// entry: the point's depth (a positive float, whose bits order as the
// value does) above its index among the pass's points, so that splatting
// keeps the nearest with an atomic minimum whatever the order the threads
// splat in, and the z-buffer is the frame itself. The point's position,
// normal, flags, kind and object are read from the pass's drawing through
// source(i): copying them into the frame would write five times the memory,
// which costs more than the splatting.
struct FrameBuffer {
  using Entry = std::uint64_t;
  static constexpr std::uint32_t no_source = std::numeric_limits<std::uint32_t>::max();
  static constexpr Entry empty = std::numeric_limits<Entry>::max();

  int width = 0, height = 0;
  Plane<Entry> nearest;
  // 0, or 1 + the index of the contour line drawn there (render/contours.h);
  // empty: no contours. resize leaves it to mark_contours.
  Plane<std::uint8_t> contour;

  // The entry of the pass's point `index` at `depth` (>= 0), `index` < no_source.
  static Entry entry(float depth, std::uint32_t index) { return Entry{std::bit_cast<std::uint32_t>(depth)} << 32 | index; }

  // Sizes the frame for a width x height image (contents unspecified).
  void resize(int w, int h);
  std::size_t size() const { return nearest.size(); }
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x); }
  bool empty_at(std::size_t i) const { return nearest[i] == empty; }
  // Along the view direction; infinity where nothing is drawn.
  float depth(std::size_t i) const {
    return empty_at(i) ? std::numeric_limits<float>::infinity() : std::bit_cast<float>(static_cast<std::uint32_t>(nearest[i] >> 32));
  }
  // The index of the pass's point drawn at pixel i, or no_source.
  std::uint32_t source(std::size_t i) const { return static_cast<std::uint32_t>(nearest[i] & no_source); }
  // Pixel i shows nothing.
  void clear(std::size_t i) { nearest[i] = empty; }
  // Pixel i shows the pass's point `index` at `at_depth`.
  void set(std::size_t i, std::uint32_t index, float at_depth) { nearest[i] = entry(at_depth, index); }
};

}  // namespace isocloud::render
