#include "point_arena.h"

namespace isocloud::runtime {

CloudPoint* PointArena::room(std::size_t n) {
  if (blocks_.empty()) blocks_.emplace_back(block_points);  // default-initialised: no page is touched until written
  if (used_ + n > block_points) {
    if (++current_ == blocks_.size()) blocks_.emplace_back(block_points);
    used_ = 0;
  }
  return blocks_[current_].data() + used_;
}

void PointArena::keep(std::size_t n, std::vector<std::span<const CloudPoint>>& spans) {
  const CloudPoint* first = blocks_[current_].data() + used_;
  used_ += n;
  if (n == 0) return;
  if (!spans.empty() && spans.back().data() + spans.back().size() == first) {
    spans.back() = {spans.back().data(), spans.back().size() + n};
  } else {
    spans.push_back({first, n});
  }
}

void PointArena::reuse() {
  current_ = 0;
  used_ = 0;
}

}  // namespace isocloud::runtime
