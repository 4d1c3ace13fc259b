// Dual contouring's quadratic error function (docs/mesh.md), and the small
// symmetric solves the mesher makes: a vertex from the tangent planes at a
// node's roots, and a least-squares step towards where grad f vanishes.
#pragma once

#include <array>
#include <span>

#include "vec3.h"

namespace isocloud::runtime::mesh {

using Matrix3 = std::array<std::array<double, 3>, 3>;

// The sum of squared distances to the tangent planes at a node's roots.
// Its minimum nearest the roots' mean (directions whose eigenvalue is under
// a tenth of the largest left at the mean) lies on a crease or corner where
// planes of different directions meet, and on the tangent plane where they agree.
struct QuadraticError {
  Matrix3 a{};
  Vec3 b{}, sum{};
  int points = 0;

  void add(const Vec3& p, const Vec3& unit_normal);
  // A root without a usable normal counts towards the mean only.
  void add_mass(const Vec3& p);
  // The sheets' errors with equal weight, each over its roots: a sheet cut
  // at one edge counts as much as one cut at five.
  static QuadraticError of_sheets(std::span<const QuadraticError> sheets);
  // Outside the node [lo, hi], the minimum is another node's feature: a
  // sheet's vertex is then the roots' mean, inside, which the projection
  // moves onto the surface; where sheets may cross (`clamp`), it is slid
  // along a crease into the node, or else clamped into it.
  Vec3 minimum(const Vec3& lo, const Vec3& hi, bool clamp) const;
  // The roots' mean.
  Vec3 mass() const { return {sum[0] / points, sum[1] / points, sum[2] / points}; }
};

// The damped least-squares (Levenberg-Marquardt) step d minimising
// |J d + r|^2 + damping * trace(J^T J) / 3 * |d|^2: where J is nearly
// singular (along a crossing line grad f stays zero, and near a pinch point
// Newton's full step slides along the line towards it), the damping keeps
// the step to the directions in which r falls fastest.
Vec3 least_squares_step(const Matrix3& j, const Vec3& r, double damping);

}  // namespace isocloud::runtime::mesh
