// The singular flag of a surface's points (docs/algorithm.md, "Singular
// points"): a point is singular when the surface has a singular point,
// f = 0 and grad f = 0, within one node diagonal of it (where sheets cross,
// on rays, at a cone's apex, at an isolated point). It is a property of the
// point and the surface near it, not of where the lattice falls, and two
// sheets that come close without meeting have no such point between them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "isocloud/runtime/surface_functions.h"

namespace isocloud::runtime {

// The plotting nodes of a batch of points, in columns, node i of point i:
// each node's box and f at its corners (corner k at offset
// (k & 1, (k >> 1) & 1, k >> 2)).
struct NodeColumns {
  static constexpr std::size_t capacity = 1024;
  // A cache line longer than the capacity: columns 8 KiB apart would put
  // point i of all fourteen in one set of the first-level cache. (Also room
  // for rules::edge_root_centroids' reads past the last point.)
  using Column = std::array<double, capacity + 8>;
  std::array<Column, 3> lo, hi;
  std::array<Column, 8> value;
};

class SingularPoints {
 public:
  // node: the sides of a plotting node.
  explicit SingularPoints(const std::array<double, 3>& node);

  // The first screen, free of evaluations: allow[i], whether the corners
  // of node i leave room for a singular point within a node diagonal of
  // point i, at (x, y, z)[i], where f and its gradient are value[0..3][i];
  // for the first n points (and the columns' padding, to a whole number of
  // vectors, in which allow has room). The corners' departures from the
  // tangent plane at the point give the second-order change of f along
  // eight directions; |grad f| beyond what that change can cancel within
  // the reach rules a critical point out.
  void corners_allow(std::size_t n, const std::array<const double*, 3>& at, const std::array<const double*, 4>& value,
                     const NodeColumns& nodes, bool* allow) const;

  // singular[i] for the n points at (x, y, z)[i], where f and its gradient
  // are value[0..3][i]; only those with screen[i] are tested further (the
  // others are singular only where the gradient is not finite). Returns the
  // gradient evaluations made.
  std::uint64_t test(const SurfaceFunctions& f, std::size_t n, const std::array<const double*, 3>& at,
                     const std::array<const double*, 4>& value, const bool* screen, bool* singular);

 private:
  // A candidate's Newton walk towards a critical point of f.
  struct Candidate {
    std::size_t index;
    std::array<double, 3> start;
    double start_slope;  // |grad f| at the start
    std::array<double, 3> at;
    double value;
    std::array<double, 3> gradient;
    double hessian;  // its Frobenius norm at the last step
    bool alive;
  };
  void probe(const SurfaceFunctions& f, std::size_t n, const std::array<const double*, 3>& at,
             const std::array<const double*, 4>& value, const bool* screen, bool* singular);
  void newton(const SurfaceFunctions& f, std::vector<Candidate>& candidates);
  void step(std::size_t first, double eps);
  void evaluate(const SurfaceFunctions& f, std::size_t n);

  double h_;      // the node's largest side
  double reach_;  // its diagonal
  std::vector<std::size_t> candidates_, probed_;
  std::vector<Candidate> walks_;
  std::vector<Candidate*> stepping_;  // the walks still alive, for step()
  std::array<std::vector<double>, 3> at_;
  std::array<std::vector<double>, 4> out_;
  std::uint64_t evaluations_ = 0;
};

}  // namespace isocloud::runtime
