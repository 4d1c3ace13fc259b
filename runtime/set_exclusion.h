// The exclusion test of an implicit set over boxes: a box is excluded when
// any of the set's functions' tests excludes it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "isocloud/runtime/implicit_set.h"

namespace isocloud::runtime {

// What a box's test leaves for the boxes inside it: its centre and each
// function's FormStart, where some function's test is the mean-value form
// (the others' starts are unbounded).
struct BoxForm {
  std::array<double, 3> centre{};
  std::array<FormStart, max_set_functions> functions{};
  bool known = false;
};

class SetExclusion {
 public:
  static constexpr std::size_t batch = 64;  // the most boxes of one call

  // Makes each function's exclusion test: the object is for one thread.
  explicit SetExclusion(const ImplicitSet& set);

  // holds[i]: whether box i (of n <= batch) may hold the set, that is, no
  // function's test excludes it. Sound as the functions' tests are.
  // pole[i] (where pole is given): whether some function's enclosure over
  // box i is unbounded both ways (may_hold_pole). forms[i] (where forms is
  // given): what box i's test leaves for the boxes inside it, if it holds.
  void test(std::size_t n, const isocloud_interval* x, const isocloud_interval* y, const isocloud_interval* z,
            bool* holds, bool* pole = nullptr, BoxForm* forms = nullptr);

  // Which of the eight children of a box that holds the set the box's form
  // excludes, as bit c for child c, whose side on axis a is halves[a][(c >> a) & 1]: some
  // function's F(c) + G.(child - c) leaves no room for a zero. Sound as the
  // form is, for a few products; where a child's own test would exclude it,
  // most often this does (docs/algorithm.md).
  using Halves = std::array<std::array<isocloud_interval, 2>, 3>;
  static std::uint8_t children_excluded(const BoxForm& parent, std::size_t functions, const Halves& halves);

 private:
  std::vector<BoxEnclosure> enclosures_;
  std::array<isocloud_interval, batch> out_{};
  std::array<FormStart, batch> starts_{};
};

}  // namespace isocloud::runtime
