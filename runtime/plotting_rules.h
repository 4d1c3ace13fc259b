// The plotting rules of the paper's Section II (docs/algorithm.md), as pure
// functions shared by every engine: what a plotting node's corners say, where
// its render point goes, when it is singular, when pruning discards it, and
// the lattice every node's coordinates come from.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include "isocloud/runtime/surface_functions.h"

namespace isocloud::runtime {

// Closeness of a point to f = 0 in the pruning test: |f| (the paper), or the
// first-order distance |f| / |grad f|.
enum class Closeness { Value, Distance };

}  // namespace isocloud::runtime

namespace isocloud::runtime::rules {

// f at a node's eight corners, corner k at offset (k & 1, (k >> 1) & 1, k >> 2).
using Corners = std::array<double, 8>;

// What one value says for point sampling: AtMostZero and AtLeastZero for a
// finite value <= 0 and >= 0 (NaN, f undefined there, and an infinity, a pole
// or an overflow, count as neither sign: they say nothing of where f is zero;
// docs/algorithm.md, "Undefined and infinite values"), Finite for a finite
// value, Zero for an exact zero. A node's corners say what their bits or'ed
// together say.
enum SampleBit : std::uint8_t { AtMostZero = 1, AtLeastZero = 2, Finite = 4, Zero = 8 };
inline std::uint8_t sample_bits(double v);
inline std::uint8_t sample_bits(const Corners& corner);
inline bool changes_sign(std::uint8_t bits) { return (bits & (AtMostZero | AtLeastZero)) == (AtMostZero | AtLeastZero); }

// Point sampling: some finite corner value <= 0 and some >= 0.
inline bool changes_sign(const Corners& corner);

// The axes (bit a for axis a) on whose upper face lie all of a node's zero
// corners, while its other corners are of one strict sign and the face's of
// that sign or zero: the surface only touches that face from this node. The
// node across the face has those zeros on its lower face and holds them, so
// that a surface on a lattice plane (or a line or point on the lattice)
// gives one point per cell, not one per node that shares it.
inline unsigned zeros_on_upper_faces(const Corners& corner);

// Whether some corner value is finite: a node without one, and without a
// sign change, holds no point.
inline bool some_finite(const Corners& corner);

// The largest |f| over the corners (0 when all are NaN).
inline double corner_spread(const Corners& corner);

// Coordinate of lattice index i at `depth` on an axis from lo to hi. The one
// formula for every node and corner: the same double for the same integer at
// a depth, whichever node asks, so neighbours share faces and corners exactly.
inline double lattice_coordinate(double lo, double hi, std::int64_t i, int depth);
// The side on `axis` of the box's cell i at `depth`: from coordinate i to i + 1.
inline isocloud_interval lattice_side(const Box& box, std::size_t axis, std::int64_t i, int depth) {
  return isocloud_iv_make(lattice_coordinate(box.lo[axis], box.hi[axis], i, depth),
                          lattice_coordinate(box.lo[axis], box.hi[axis], i + 1, depth));
}

// The render point of a node from lo to hi: its centre, or (Table I's "PC")
// the centroid of the edge roots, each placed by linear interpolation of the
// corner values on edges whose two values are finite and of opposite signs;
// the centre where there is no such edge. Finite for a finite node.
inline std::array<double, 3> node_centre(const std::array<double, 3>& lo, const std::array<double, 3>& hi);
inline std::array<double, 3> edge_root_centroid(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                                         const Corners& corner);

// The edge-root centroids of n nodes at once, node i's from lo[a][i],
// hi[a][i] and corner[k][i] into centroid[a][i]: each the bits of
// edge_root_centroid, as many nodes at a time as the target's vectors hold
// (a render point's twelve divisions were most of its cost). The columns
// are wherever the caller keeps its nodes; each is read, and the centroids
// written, up to n rounded up to a multiple of column_lanes, whatever the
// columns hold there.
inline constexpr std::size_t column_lanes = 8;  // the doubles of the widest vectors
struct CentroidColumns {
  std::array<const double*, 3> lo, hi;
  std::array<const double*, 8> corner;
  std::array<double*, 3> centroid;
};
void edge_root_centroids(std::size_t n, const CentroidColumns& c);

// The first n gradients (x[i], y[i], z[i]) made a surface's unit normals in
// place, a vector's width at a time: each divided by its length as
// std::hypot(x, y, z) finds it in libstdc++ (the largest magnitude times the
// root of the squares scaled by it, which cannot overflow), so bit for bit
// the scalar normal; 0 where that length is 0 or not finite. The columns are
// read and written up to n rounded up to a multiple of column_lanes.
void unit_normals(std::size_t n, double* x, double* y, double* z);

// Whether a point's gradient of length `gradient_length` predicts much less
// change across a node of size h than its corners show (`spread`), or is not
// finite: then f varies to second order there (crossing sheets, rays,
// singular points) and the normal is not to be trusted.
inline bool singular(double gradient_length, double h, double spread);

// Whether two gradients are (nearly) parallel, the sine of their angle below
// `parallel_sine`, or one vanishes: the curve f = g = 0 has no tangent there.
inline constexpr double parallel_sine = 0.1;
inline bool nearly_parallel(const std::array<double, 3>& a, const std::array<double, 3>& b);

// Pruning (Section II-A): a node without a sign change is a false positive
// when at least this many of its 26 neighbours are closer to the set and may
// hold it.
inline constexpr int false_positive_neighbours = 3;
inline bool false_positive(int closer_holding) { return closer_holding >= false_positive_neighbours; }

inline double closeness(Closeness kind, double value, double gradient_length);
// Closeness to a set of several functions' zeros: the largest of theirs, NaN
// if any is NaN (a NaN is never closer).
inline double set_closeness(std::span<const double> per_function);

// Whether the closed boxes [lo, hi] and `region` meet.
inline bool meets(const Box& region, const std::array<double, 3>& lo, const std::array<double, 3>& hi);

// The definitions, inline: they run for every plotting node.
// Without branches, so that a loop over many values is vectorised.
inline std::uint8_t sample_bits(double v) {
  const bool finite = std::fabs(v) <= std::numeric_limits<double>::max();
  return static_cast<std::uint8_t>((finite & (v <= 0)) * AtMostZero | (finite & (v >= 0)) * AtLeastZero |
                                   finite * Finite | (v == 0) * Zero);
}

inline std::uint8_t sample_bits(const Corners& corner) {
  std::uint8_t bits = 0;
  for (double v : corner) bits = static_cast<std::uint8_t>(bits | sample_bits(v));
  return bits;
}

inline bool changes_sign(const Corners& corner) { return changes_sign(sample_bits(corner)); }

inline unsigned zeros_on_upper_faces(const Corners& corner) {
  unsigned axes = 0;
  for (int a = 0; a < 3; ++a) {
    bool below_positive = true, below_negative = true, face_not_negative = true, face_not_positive = true;
    for (std::size_t k = 0; k < 8; ++k) {
      const double v = corner[k];
      if (((k >> a) & 1) == 0) {
        below_positive = below_positive && v > 0;
        below_negative = below_negative && v < 0;
      } else {
        face_not_negative = face_not_negative && v >= 0;
        face_not_positive = face_not_positive && v <= 0;
      }
    }
    if ((below_positive && face_not_negative) || (below_negative && face_not_positive)) axes |= 1U << a;
  }
  return axes;
}

inline bool some_finite(const Corners& corner) { return (sample_bits(corner) & Finite) != 0; }

inline double corner_spread(const Corners& corner) {
  double s = 0;
  for (double v : corner) s = std::max(s, std::fabs(v));
  return s;
}

inline double lattice_coordinate(double lo, double hi, std::int64_t i, int depth) {
  // 2^-depth from its exponent bits (std::ldexp is a call): exact, as is i * 2^-depth.
  const double step = std::bit_cast<double>(static_cast<std::uint64_t>(1023 - depth) << 52);
  return lo + (hi - lo) * (static_cast<double>(i) * step);
}

inline std::array<double, 3> node_centre(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  return {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
}

inline std::array<double, 3> edge_root_centroid(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                                         const Corners& corner) {
  using Column = std::array<double, column_lanes>;
  std::array<Column, 3> l{}, h{}, centroid{};
  std::array<Column, 8> values{};
  CentroidColumns c{};
  for (std::size_t a = 0; a < 3; ++a) {
    l[a][0] = lo[a];
    h[a][0] = hi[a];
    c.lo[a] = l[a].data();
    c.hi[a] = h[a].data();
    c.centroid[a] = centroid[a].data();
  }
  for (std::size_t k = 0; k < 8; ++k) {
    values[k][0] = corner[k];
    c.corner[k] = values[k].data();
  }
  edge_root_centroids(1, c);
  return {centroid[0][0], centroid[1][0], centroid[2][0]};
}

// One smooth sheet through the node keeps every corner within sqrt(3)/2 node
// widths of it, so |grad| h >= 1.15 max|f| to first order; below half that,
// f varies to second order.
inline bool singular(double gradient_length, double h, double spread) {
  return !(gradient_length * h > 0.5 * spread) || !std::isfinite(gradient_length);
}

inline bool nearly_parallel(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const double cross = std::hypot(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
  const double scale = std::hypot(a[0], a[1], a[2]) * std::hypot(b[0], b[1], b[2]);
  return !(cross > parallel_sine * scale) || !std::isfinite(scale);
}

inline double closeness(Closeness kind, double value, double gradient_length) {
  return kind == Closeness::Value ? std::fabs(value) : std::fabs(value) / gradient_length;
}

inline double set_closeness(std::span<const double> per_function) {
  double c = 0;
  for (double v : per_function) {
    if (std::isnan(v)) return v;
    c = std::max(c, v);
  }
  return c;
}

inline bool meets(const Box& region, const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  for (std::size_t a = 0; a < 3; ++a) {
    if (!(lo[a] <= region.hi[a] && hi[a] >= region.lo[a])) return false;
  }
  return true;
}

}  // namespace isocloud::runtime::rules
