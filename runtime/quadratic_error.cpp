#include "quadratic_error.h"

#include <algorithm>
#include <cmath>

namespace isocloud::runtime::mesh {

namespace {

// Eigen-decomposition of a symmetric 3x3 matrix by Jacobi rotations.
void symmetric_eigen(std::array<std::array<double, 3>, 3> a, Vec3& values, std::array<Vec3, 3>& vectors) {
  std::array<std::array<double, 3>, 3> v = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  for (int sweep = 0; sweep < 12; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (!(off > 1e-30 * (a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2]))) break;
    for (std::size_t p = 0; p < 2; ++p)
      for (std::size_t q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t = (theta >= 0 ? 1 : -1) / (std::fabs(theta) + std::sqrt(theta * theta + 1));
        const double cs = 1 / std::sqrt(t * t + 1), sn = t * cs;
        for (std::size_t k = 0; k < 3; ++k) {
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = cs * akp - sn * akq, a[k][q] = sn * akp + cs * akq;
        }
        for (std::size_t k = 0; k < 3; ++k) {
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = cs * apk - sn * aqk, a[q][k] = sn * apk + cs * aqk;
        }
        for (std::size_t k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = cs * vkp - sn * vkq, v[k][q] = sn * vkp + cs * vkq;
        }
      }
  }
  for (std::size_t i = 0; i < 3; ++i) {
    values[i] = a[i][i];
    vectors[i] = {v[0][i], v[1][i], v[2][i]};
  }
}

// Moves x along d to the point of the line x + t d in [lo, hi] nearest x,
// if the line meets the box.
void slide_into(Vec3& x, const Vec3& d, const Vec3& lo, const Vec3& hi) {
  double from = -INFINITY, to = INFINITY;
  for (std::size_t i = 0; i < 3; ++i) {
    if (d[i] == 0) {
      if (!(x[i] >= lo[i] && x[i] <= hi[i])) return;
      continue;
    }
    const double a = (lo[i] - x[i]) / d[i], b = (hi[i] - x[i]) / d[i];
    from = std::max(from, std::min(a, b)), to = std::min(to, std::max(a, b));
  }
  if (!(from <= to)) return;
  const double t = std::clamp(0.0, from, to);
  for (std::size_t i = 0; i < 3; ++i) x[i] += t * d[i];
}

}  // namespace

void QuadraticError::add(const Vec3& p, const Vec3& n) {
  const double d = dot(n, p);
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) a[i][j] += n[i] * n[j];
    b[i] += n[i] * d;
    sum[i] += p[i];
  }
  ++points;
}

void QuadraticError::add_mass(const Vec3& p) {
  for (std::size_t i = 0; i < 3; ++i) sum[i] += p[i];
  ++points;
}

QuadraticError QuadraticError::of_sheets(std::span<const QuadraticError> sheets) {
  QuadraticError all;
  for (const QuadraticError& s : sheets) {
    const double w = 1.0 / s.points;
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) all.a[i][j] += w * s.a[i][j];
      all.b[i] += w * s.b[i];
      all.sum[i] += w * s.sum[i];
    }
  }
  all.points = static_cast<int>(sheets.size());
  return all;
}

Vec3 QuadraticError::minimum(const Vec3& lo, const Vec3& hi, bool clamp) const {
  const Vec3 mass = this->mass();
  Vec3 values;
  std::array<Vec3, 3> vectors;
  symmetric_eigen(a, values, vectors);
  const double largest = std::max({values[0], values[1], values[2]});
  Vec3 residual{b[0], b[1], b[2]};  // b - A mass
  for (std::size_t i = 0; i < 3; ++i) residual[i] -= dot(a[i], mass);
  Vec3 x = mass;
  int free_directions = 0;
  std::size_t free = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    if (!(values[k] > 0.1 * largest)) {
      ++free_directions, free = k;
      continue;
    }
    const double along = dot(vectors[k], residual) / values[k];
    for (std::size_t i = 0; i < 3; ++i) x[i] += along * vectors[k][i];
  }
  if (clamp && free_directions == 1) slide_into(x, vectors[free], lo, hi);
  for (std::size_t i = 0; i < 3; ++i) {
    if (!std::isfinite(x[i])) return mass;
    if (!(x[i] >= lo[i] && x[i] <= hi[i]) && !clamp) return mass;
    x[i] = std::clamp(x[i], lo[i], hi[i]);
  }
  return x;
}

Vec3 least_squares_step(const Matrix3& j, const Vec3& r, double damping) {
  Matrix3 normal{};
  Vec3 rhs{};
  for (std::size_t p = 0; p < 3; ++p) {
    for (std::size_t q = 0; q < 3; ++q)
      for (std::size_t k = 0; k < 3; ++k) normal[p][q] += j[k][p] * j[k][q];
    for (std::size_t k = 0; k < 3; ++k) rhs[p] -= j[k][p] * r[k];
  }
  const double lambda = damping * (normal[0][0] + normal[1][1] + normal[2][2]) / 3;
  Vec3 values;
  std::array<Vec3, 3> vectors;
  symmetric_eigen(normal, values, vectors);
  Vec3 step{0, 0, 0};
  for (std::size_t k = 0; k < 3; ++k) {
    if (!(values[k] + lambda > 0)) continue;
    const double along = dot(vectors[k], rhs) / (values[k] + lambda);
    for (std::size_t i = 0; i < 3; ++i) step[i] += along * vectors[k][i];
  }
  return step;
}

}  // namespace isocloud::runtime::mesh
