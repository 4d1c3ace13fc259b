// What the engine needs of a surface: batch evaluators and an exclusion test
// behind plain callables, so that the runtime never sees how they were made
// (any back end of codegen/evaluator.h, or a test double).
#pragma once

#include <array>
#include <functional>
#include <memory>

#include "isocloud/codegen/evaluator.h"

namespace isocloud::runtime {

// The start of the mean-value form over a box X with centre c: F(c) and G,
// enclosing grad f over X. They enclose f over any box B inside X as well,
// F(c) + G.(B - c), so that a node's children are tested by its form for a
// few products (docs/algorithm.md, "Children tested by their parent's form").
struct FormStart {
  isocloud_interval centre_value;
  std::array<isocloud_interval, 3> gradient;
};

// An exclusion test over boxes: out[i] encloses f over box i (NaN bounds: f
// is defined nowhere there). Where `starts` is given and the test is the
// mean-value form, it writes starts[i] for each box that it cannot exclude,
// and returns true; other tests return false. One per thread, since some
// tests keep state.
using BoxEnclosure = std::function<bool(std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                                        const isocloud_interval* z, isocloud_interval* out, FormStart* starts)>;

// Whether an enclosure leaves room for a zero: the exclusion test's verdict
// (NaN bounds, f defined nowhere in the box, exclude it).
inline bool may_hold_surface(isocloud_interval r) { return r.lo <= 0 && r.hi >= 0; }

// Whether an enclosure is unbounded both ways, as over a pole where f jumps
// from -inf to +inf: there a sign change at the corners proves no zero.
inline bool may_hold_pole(isocloud_interval r) { return r.lo == -INFINITY && r.hi == INFINITY; }

// out[i] = f(x[i], y[i], z[i]).
using PointBatch = std::function<void(std::size_t n, const double* x, const double* y, const double* z, double* out)>;
// value[i] = f and (gx, gy, gz)[i] = grad f at (x[i], y[i], z[i]).
using GradientBatch = std::function<void(std::size_t n, const double* x, const double* y, const double* z,
                                         double* value, double* gx, double* gy, double* gz)>;

// batch and gradient_batch may be called from any number of threads at once.
struct SurfaceFunctions {
  PointBatch batch;
  GradientBatch gradient_batch;
  // Makes the exclusion test for one thread.
  std::function<BoxEnclosure()> make_enclosure;
  // What the functions above call (null for a test double); it keeps its code alive.
  std::shared_ptr<const codegen::Evaluator> evaluator;
  // Whether f may have a pole (a division, tan, a negative or real power):
  // then a sign change at a node's corners may be a jump through infinity,
  // and the engine asks the exclusion test whether it is (docs/algorithm.md).
  bool may_have_poles = false;
};

struct Box {
  std::array<double, 3> lo{-1, -1, -1};
  std::array<double, 3> hi{1, 1, 1};
  bool operator==(const Box&) const = default;
};

// A closed half-space: the points p with normal . p + offset >= 0 (one
// plane of a view's frustum, say).
struct HalfSpace {
  std::array<double, 3> normal;
  double offset;
  bool operator==(const HalfSpace&) const = default;
};

}  // namespace isocloud::runtime
