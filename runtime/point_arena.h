// Where one thread's tasks write their points: large blocks filled in order
// and never moved, so that a point is written once (no vector regrowth) and
// a task's points are a few spans to copy into the cloud; once they are
// copied, the blocks are written again from the first (cloud_assembly.h).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "isocloud/runtime/engine.h"

namespace isocloud::runtime {

class PointArena {
 public:
  // Points per block: 14 MiB, backed by huge pages (LargeAllocator).
  static constexpr std::size_t block_points = std::size_t{1} << 19;

  // Room for n <= block_points points, contiguous; valid until reuse() or
  // the arena's end. The caller writes them, then records them with `keep`.
  CloudPoint* room(std::size_t n);
  // Appends the first n points of the last room() to `spans` (merged with
  // the last span when they adjoin).
  void keep(std::size_t n, std::vector<std::span<const CloudPoint>>& spans);
  // Writes from the start of the first block again: the spans kept so far
  // must no longer be read.
  void reuse();

 private:
  std::vector<PointList> blocks_;
  std::size_t current_ = 0;  // the block being filled
  std::size_t used_ = 0;     // of the current block
};

}  // namespace isocloud::runtime
