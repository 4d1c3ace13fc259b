// Rays and segments of them, for tests of the ray kernel (header only, as
// boxes.h).
#pragma once

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "isocloud/codegen/evaluator_ops.h"

namespace isocloud::testing {

// {ox, oy, oz, dx, dy, dz}, as P_ray_batch takes it.
using Ray = std::array<double, 6>;

// An origin in [-spread, spread]^3 and a direction of length 0.1 to 3 (log-uniform), not unit.
inline Ray random_ray(std::mt19937& rng, double spread = 2) {
  std::uniform_real_distribution<double> origin(-spread, spread), unit(-1, 1), log_length(std::log(0.1), std::log(3.0));
  Ray r{};
  for (int k = 0; k < 3; ++k) r[k] = origin(rng);
  double norm = 0;
  for (int k = 3; k < 6; ++k) norm += (r[k] = unit(rng)) * r[k];
  const double length = std::exp(log_length(rng)) / std::sqrt(std::fmax(norm, 1e-12));
  for (int k = 3; k < 6; ++k) r[k] *= length;
  return r;
}

// Parameter intervals centred in [-1, 1], of widths 1e-9 to 2 (log-uniform),
// one in eight degenerate ([s, s]).
inline std::vector<isocloud_interval> random_segments(std::mt19937& rng, int count) {
  std::uniform_real_distribution<double> centre(-1, 1), log_width(std::log(1e-9), std::log(2.0));
  std::vector<isocloud_interval> t;
  for (int i = 0; i < count; ++i) {
    const double c = centre(rng), w = i % 8 == 7 ? 0.0 : std::exp(log_width(rng));
    t.push_back(isocloud_iv_make(c - w / 2, c + w / 2));
  }
  return t;
}

// The box o + t d, as the ray kernel computes it.
inline std::array<isocloud_interval, 3> ray_box(const Ray& r, isocloud_interval t) {
  return {isocloud_iv_ray_side(r[0], r[3], t), isocloud_iv_ray_side(r[1], r[4], t), isocloud_iv_ray_side(r[2], r[5], t)};
}

// The point o + s d, in doubles.
inline std::array<double, 3> ray_point(const Ray& r, double s) {
  return {r[0] + s * r[3], r[1] + s * r[4], r[2] + s * r[5]};
}

}  // namespace isocloud::testing
