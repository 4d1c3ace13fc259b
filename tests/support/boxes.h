// Boxes and the points in them, for tests of interval enclosures (header
// only: the support library does not link codegen).
#pragma once

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "isocloud/codegen/evaluator_ops.h"

namespace isocloud::testing {

struct Box {
  isocloud_interval side[3];
};

// Whether r holds v; a NaN v (f undefined at the point) needs nothing.
inline bool encloses(isocloud_interval r, double v) {
  if (std::isnan(v)) return true;
  if (isocloud_iv_is_empty(r)) return false;
  if (v == INFINITY) return r.hi == INFINITY;
  if (v == -INFINITY) return r.lo == -INFINITY;
  return r.lo <= v && v <= r.hi;
}

// A box centred in [-spread, spread]^3 with sides from 1e-6 to 4, log-uniform.
inline Box random_box(std::mt19937& rng, double spread = 2) {
  std::uniform_real_distribution<double> centre(-spread, spread), log_width(std::log(1e-6), std::log(4.0));
  Box b{};
  for (auto& s : b.side) {
    const double c = centre(rng), w = std::exp(log_width(rng));
    s = isocloud_iv_make(c - w / 2, c + w / 2);
  }
  return b;
}

// Corners, centre and random points of the box.
inline std::vector<std::array<double, 3>> points_in(const Box& b, std::mt19937& rng, int random_points) {
  std::vector<std::array<double, 3>> points;
  for (int corner = 0; corner < 8; ++corner) {
    std::array<double, 3> p{};
    for (int a = 0; a < 3; ++a) p[a] = (corner >> a) & 1 ? b.side[a].hi : b.side[a].lo;
    points.push_back(p);
  }
  points.push_back({isocloud_iv_mid(b.side[0]), isocloud_iv_mid(b.side[1]), isocloud_iv_mid(b.side[2])});
  std::uniform_real_distribution<double> t(0, 1);
  for (int i = 0; i < random_points; ++i) {
    std::array<double, 3> p{};
    for (int a = 0; a < 3; ++a) p[a] = std::fmin(b.side[a].lo + t(rng) * (b.side[a].hi - b.side[a].lo), b.side[a].hi);
    points.push_back(p);
  }
  return points;
}

}  // namespace isocloud::testing
