// What the engine needs of a surface: evaluators behind plain function
// pointers, so that the runtime never sees how they were made (JIT, emitted
// code or a test double).
#pragma once

#include <array>
#include <functional>
#include <memory>

#include "isocloud/codegen/compiled.h"

namespace isocloud::runtime {

// An exclusion test over boxes: out[i] encloses f over box i (NaN bounds: f
// is defined nowhere there). One per thread, since some tests keep state.
using BoxEnclosure = std::function<void(std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                                        const isocloud_interval* z, isocloud_interval* out)>;

// Whether an enclosure leaves room for a zero: the exclusion test's verdict
// (NaN bounds, f defined nowhere in the box, exclude it).
inline bool may_hold_surface(isocloud_interval r) { return r.lo <= 0 && r.hi >= 0; }

struct SurfaceFunctions {
  codegen::BatchFn batch;
  codegen::GradientBatchFn gradient_batch;
  // Makes the exclusion test for one thread.
  std::function<BoxEnclosure()> make_enclosure;
  std::shared_ptr<const void> keep_alive;  // whatever owns the code behind the pointers
};

struct Box {
  std::array<double, 3> lo{-1, -1, -1};
  std::array<double, 3> hi{1, 1, 1};
  bool operator==(const Box&) const = default;
};

}  // namespace isocloud::runtime
