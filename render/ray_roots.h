// Sound root isolation along one ray, the interval ray casting that the
// paper compares its point clouds with (Section VII, Table IV): the first
// root of f(e + s d), s in [0, length], found by splitting s-intervals and
// passing over those whose enclosure of f leaves out zero, then refined by
// the Illinois method on the point kernel.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>

#include <glm/vec3.hpp>

#include "isocloud/codegen/evaluator.h"

namespace isocloud::render {

struct RootSearch {
  double eps = 1e-9;  // roots are isolated to s-intervals this wide (raised to root_resolution)
  std::size_t max_segments = std::size_t{1} << 14;  // enclosures per search: the work limit
  // Whether a root is drawn; those where it is false are passed over (a
  // clipping). Empty: every root.
  std::function<bool(const glm::dvec3&)> keep;
};

// What searches cost, summed over searches.
struct RootWork {
  std::size_t segments = 0;  // enclosures evaluated
  std::size_t at_limit = 0;  // searches given up at max_segments
  std::size_t rejected = 0;  // candidates where f did not vanish within the tolerance (or not kept)

  RootWork& operator+=(const RootWork& other) {
    segments += other.segments;
    at_limit += other.at_limit;
    rejected += other.rejected;
    return *this;
  }
};

struct Root {
  double s;  // along the ray from its entry point
  double value;
  glm::dvec3 gradient;
  bool sign_change;  // bracketed by a change of sign; else a segment no enclosure excluded (a tangency or singular point)
};

// The width to which roots on [0, length] are isolated: eps, raised to 8
// units in the last place of `length`, since a narrower segment cannot be
// split into distinct doubles (eps = 1e-16 on a box of side 2 becomes 3.6e-15).
double root_resolution(double eps, double length);

// Whether f vanishes at a point to within the tolerance of a root isolated to
// `width`: |value| <= |gradient| * width + rounding, where `rounding` is the
// radius of f's interval enclosure at the point (its evaluation error).
bool vanishes_within(double value, const glm::dvec3& gradient, double rounding, double width);

// The first root of f along the ray from `entry` in the unit `direction`,
// s in [0, length], as the interval test sees it: no segment holding a
// sign change is passed over, and a root is reported only where f vanishes
// within the tolerance (vanishes_within at root_resolution) and is bounded
// around it (not a pole). f's evaluator must have the point, gradient and
// ray kernels. Empty where there is none, or where the search reached its
// work limit (counted in `work`). Thread-safe, with a scratch stack per
// thread: `search.keep` must not itself cast rays on the same thread.
std::optional<Root> first_root(const codegen::Evaluator& f, const glm::dvec3& entry, const glm::dvec3& direction,
                               double length, const RootSearch& search, RootWork& work);

}  // namespace isocloud::render
