// The exclusion test of an implicit set over boxes: a box is excluded when
// any of the set's functions' tests excludes it.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "isocloud/runtime/implicit_set.h"

namespace isocloud::runtime {

class SetExclusion {
 public:
  static constexpr std::size_t batch = 64;  // the most boxes of one call

  // Makes each function's exclusion test: the object is for one thread.
  explicit SetExclusion(const ImplicitSet& set);

  // holds[i]: whether box i (of n <= batch) may hold the set, that is, no
  // function's test excludes it. Sound as the functions' tests are.
  // pole[i] (where pole is given): whether some function's enclosure over
  // box i is unbounded both ways (may_hold_pole).
  void test(std::size_t n, const isocloud_interval* x, const isocloud_interval* y, const isocloud_interval* z,
            bool* holds, bool* pole = nullptr);

 private:
  std::vector<BoxEnclosure> enclosures_;
  std::array<isocloud_interval, batch> out_{};
};

}  // namespace isocloud::runtime
