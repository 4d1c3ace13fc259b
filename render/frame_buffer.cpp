#include "isocloud/render/frame_buffer.h"

namespace isocloud::render {

void FrameBuffer::resize(int w, int h) {
  width = w;
  height = h;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  nearest.resize(n);
}

}  // namespace isocloud::render
