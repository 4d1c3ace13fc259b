// The render point of a curve f = g = 0 in a plotting node: the node centre
// moved onto the curve by minimum-norm Gauss-Newton steps (docs/algorithm.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "isocloud/runtime/surface_functions.h"

namespace isocloud::runtime {

// The minimum-norm Gauss-Newton step for (f, g) = 0: -J^T (J J^T)^-1 (f, g),
// J's rows the gradients, which moves to the nearest point of the linearised
// curve. False where J J^T is singular (a gradient vanishes or the two are
// parallel) or the step is not finite.
bool gauss_newton_step(double f, const std::array<double, 3>& grad_f, double g, const std::array<double, 3>& grad_g,
                       std::array<double, 3>& step);

// Scratch for projecting up to `capacity` points at once; one per thread.
class CurveProjector {
 public:
  static constexpr std::size_t capacity = 64;
  using Column = std::array<double, capacity>;

  // Moves each of the n <= capacity points (x, y, z columns), each the centre of a node
  // with the given sides, onto f = g = 0. on_curve[i]: the steps converged
  // (shorter than a millionth of the largest side) to a point within the
  // node enlarged by a quarter of a side all round. Afterwards f, g and their
  // gradients at the points are in value(0) and value(1) (f, fx, fy, fz).
  // Returns the number of points evaluated, for the statistics.
  std::uint64_t project(const SurfaceFunctions& f, const SurfaceFunctions& g, std::size_t n,
                        const std::array<double, 3>& sides, const std::array<double*, 3>& points, bool* on_curve);

  const std::array<Column, 4>& value(std::size_t function) const { return values_[function]; }

 private:
  static constexpr int max_steps = 48;
  // Accepted within a quarter side beyond the node (the centre's nearest
  // curve point may lie just outside a node the curve clips); the steps may
  // wander further, since the first from a centre off both surfaces can
  // overshoot where they meet at a small angle.
  static constexpr double accept = 0.75, wander = 4;
  bool within(const std::array<double*, 3>& points, std::size_t i, const std::array<double, 3>& sides, double reach) const;
  std::array<std::array<Column, 4>, 2> values_{};
  std::array<Column, 3> start_{};
  std::array<bool, capacity> active_{};
};

}  // namespace isocloud::runtime
