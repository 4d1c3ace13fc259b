// What one pass sees at each pixel: the nearest drawn point's depth,
// position, normal, flags, kind, object, and which cloud point it is.
// Producing it (splatting, or later ray casting) is kept apart from turning
// it into colours (shading), so either producer feeds the same shading.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "isocloud/runtime/large_allocator.h"

#include "isocloud/runtime/engine.h"

namespace isocloud::render {

// One quantity per pixel. Large pages and no zero-filling: a 1200 x 1200
// frame is some 50 MB, and faulting it in page by page would cost more
// than splatting.
template <class T>
using Plane = std::vector<T, runtime::LargeAllocator<T>>;

// A struct of arrays, one plane per quantity, row by row, top row first: a
// consumer reads only the planes it needs (the depth plane becomes the
// image's Z channel as it is; a contour overlay will read kind and object
// alone), and an empty pixel needs no special record.
struct FrameBuffer {
  static constexpr std::uint32_t no_source = std::numeric_limits<std::uint32_t>::max();

  int width = 0, height = 0;
  Plane<float> depth;  // along the view direction; infinity where nothing is drawn
  Plane<std::array<float, 3>> position, normal;  // world space; normal 0 where undefined
  Plane<std::uint8_t> flags;  // runtime::PointFlag bits
  Plane<runtime::ObjectKind> kind;
  Plane<std::uint8_t> object;
  Plane<std::uint32_t> source;  // the index of the cloud point drawn there, or no_source
  // 0, or 1 + the index of the contour line drawn there (render/contours.h);
  // empty: no contours. resize leaves it to mark_contours.
  Plane<std::uint8_t> contour;

  // Sizes every plane for a width x height image (contents unspecified).
  void resize(int w, int h);
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x); }
  bool empty_at(std::size_t i) const { return source[i] == no_source; }
  // Pixel i shows nothing.
  void clear(std::size_t i);
  // Pixel i shows `point`, cloud point `index`, at `at_depth`.
  void set(std::size_t i, const runtime::CloudPoint& point, std::uint32_t index, float at_depth);
};

}  // namespace isocloud::render
