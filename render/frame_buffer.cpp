#include "isocloud/render/frame_buffer.h"

namespace isocloud::render {

void FrameBuffer::resize(int w, int h) {
  width = w;
  height = h;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  depth.resize(n);
  position.resize(n);
  normal.resize(n);
  flags.resize(n);
  kind.resize(n);
  object.resize(n);
  source.resize(n);
}

void FrameBuffer::clear(std::size_t i) {
  depth[i] = std::numeric_limits<float>::infinity();
  position[i] = normal[i] = {0, 0, 0};
  flags[i] = 0;
  kind[i] = runtime::ObjectKind::Surface;
  object[i] = 0;
  source[i] = no_source;
}

void FrameBuffer::set(std::size_t i, const runtime::CloudPoint& point, std::uint32_t index, float at_depth) {
  depth[i] = at_depth;
  position[i] = {point.position[0], point.position[1], point.position[2]};
  normal[i] = {point.normal[0], point.normal[1], point.normal[2]};
  flags[i] = point.flags;
  kind[i] = point.kind;
  object[i] = point.object;
  source[i] = index;
}

}  // namespace isocloud::render
