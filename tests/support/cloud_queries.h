// Geometric questions about a point cloud for the engine's property tests:
// the points near a place, found through a hash of cells.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <unordered_map>
#include <vector>

#include "isocloud/runtime/engine.h"

namespace isocloud::testing {

using Vec3 = std::array<double, 3>;

inline double distance(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

inline Vec3 position(const runtime::CloudPoint& p) { return {p.position[0], p.position[1], p.position[2]}; }

// The points of a cloud (those `keep` accepts) in cells of side `cell`.
class PointIndex {
 public:
  PointIndex(const runtime::PointCloud& cloud, double cell,
             const std::function<bool(const runtime::CloudPoint&)>& keep = [](const runtime::CloudPoint&) { return true; })
      : cell_(cell) {
    for (const runtime::CloudPoint& p : cloud.points) {
      if (keep(p)) cells_[key(position(p))].push_back(position(p));
    }
  }

  // Whether some point lies within `radius` of q.
  bool any_within(const Vec3& q, double radius) const {
    const long reach = static_cast<long>(std::ceil(radius / cell_));
    const std::array<long, 3> c = index(q);
    for (long i = -reach; i <= reach; ++i) {
      for (long j = -reach; j <= reach; ++j) {
        for (long k = -reach; k <= reach; ++k) {
          const auto found = cells_.find(pack({c[0] + i, c[1] + j, c[2] + k}));
          if (found == cells_.end()) continue;
          for (const Vec3& p : found->second) {
            if (distance(p, q) <= radius) return true;
          }
        }
      }
    }
    return false;
  }

 private:
  std::array<long, 3> index(const Vec3& p) const {
    return {std::lround(std::floor(p[0] / cell_)), std::lround(std::floor(p[1] / cell_)), std::lround(std::floor(p[2] / cell_))};
  }
  static long pack(const std::array<long, 3>& i) { return (i[0] + 4096) + 8192 * ((i[1] + 4096) + 8192 * (i[2] + 4096)); }
  long key(const Vec3& p) const { return pack(index(p)); }

  double cell_;
  std::unordered_map<long, std::vector<Vec3>> cells_;
};

}  // namespace isocloud::testing
