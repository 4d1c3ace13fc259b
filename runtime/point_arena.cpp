#include "point_arena.h"

namespace isocloud::runtime {

CloudPoint* PointArena::room(std::size_t n) {
  if (blocks_.empty() || used_ + n > block_points) {
    blocks_.emplace_back(block_points);  // default-initialised: no page is touched until written
    used_ = 0;
  }
  return blocks_.back().data() + used_;
}

void PointArena::keep(std::size_t n, std::vector<std::span<const CloudPoint>>& spans) {
  const CloudPoint* first = blocks_.back().data() + used_;
  used_ += n;
  if (n == 0) return;
  if (!spans.empty() && spans.back().data() + spans.back().size() == first) {
    spans.back() = {spans.back().data(), spans.back().size() + n};
  } else {
    spans.push_back({first, n});
  }
}

}  // namespace isocloud::runtime
