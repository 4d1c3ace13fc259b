// The search of a quandary node for the surface (docs/algorithm.md,
// "Quandaries that hold the surface"): a node whose corners do not change
// sign, and which the exclusion test cannot exclude, may still hold a
// regular part of the surface, as where two sheets pass closer than a node
// (the slab between them misses every corner) or inside a narrow cone near
// its apex. A point of the other sign inside the node proves a zero there.
// Rays and isolated points, where f keeps its sign, are never found, so the
// paper's pruning still decides them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "isocloud/runtime/surface_functions.h"

namespace isocloud::runtime {

class QuandarySearch {
 public:
  static constexpr std::size_t capacity = 64;  // nodes of one call: a block's

  struct Node {
    std::array<double, 3> lo, hi;
    double sign;                    // +1 or -1: the sign of the node's finite corner values
    std::array<double, 3> nearest;  // the corner of smallest |f|
    double nearest_value;
  };

  struct Result {
    bool found;                   // a point of the other sign (or a zero) lies in the node
    std::array<double, 3> point;  // then: on the segment from a point of the corners' sign to it, where f = 0 to first order
    double centre_value;          // f and |grad f| at the centre, for the distance test
    double centre_slope;
  };

  // Searches each node from its centre down the gradient, in rounds of
  // line searches (a Newton step and the parabola's minimum along the line),
  // batched across nodes. Returns the gradient evaluations made.
  std::uint64_t search(const SurfaceFunctions& f, std::size_t n, const Node* nodes, Result* results);

 private:
  using Vec = std::array<double, 3>;
  // Where a node's search stands: at x, with s f(x) > 0 and grad f there.
  struct Walk {
    Vec x;
    double value;  // s f(x)
    Vec gradient;
    double slope;  // |gradient|, found once
    bool active;   // both finite and the gradient not zero
  };
  static Walk walk_from(const Vec& x, double value, const Vec& gradient);

  std::uint64_t start(const SurfaceFunctions& f, std::size_t n);
  std::size_t newton_points(std::size_t n);
  std::size_t parabola_points(std::size_t m);
  void take_minima(std::size_t second);
  void found(std::size_t i, const Vec& a, double fa, const Vec& b, double fb);
  void evaluate(const SurfaceFunctions& f, std::size_t n);

  const Node* nodes_ = nullptr;
  Result* results_ = nullptr;
  using Column = std::array<double, capacity>;
  std::array<Column, 3> at_{};      // the points evaluated
  std::array<Column, 4> value_{};   // f and its gradient there
  std::array<std::size_t, capacity> node_of_{};
  std::array<Walk, capacity> walk_{}, next_{};
  std::array<Vec, capacity> direction_{};
  std::array<double, capacity> newton_{}, exit_{};
};

// Whether a quandary node is too far from the surface to hold it: its
// centre's first-order distance |f| / |grad f| beyond the node's half
// diagonal by more than `distant_ratio`. False where either is not finite.
inline constexpr double distant_ratio = 1.0;
bool distant(double centre_value, double centre_slope, double half_diagonal);

}  // namespace isocloud::runtime
