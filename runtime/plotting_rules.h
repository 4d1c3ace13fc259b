// The plotting rules of the paper's Section II (docs/algorithm.md), as pure
// functions shared by every engine: what a plotting node's corners say, where
// its render point goes, when it is singular, when pruning discards it, and
// the lattice every node's coordinates come from.
#pragma once

#include <array>
#include <cstdint>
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

// Point sampling: some corner value <= 0 and some >= 0 (NaN counts as neither).
bool changes_sign(const Corners& corner);

// The largest |f| over the corners (0 when all are NaN).
double corner_spread(const Corners& corner);

// Coordinate of lattice index i at `depth` on an axis from lo to hi. The one
// formula for every node and corner: the same double for the same integer at
// a depth, whichever node asks, so neighbours share faces and corners exactly.
double lattice_coordinate(double lo, double hi, std::int64_t i, int depth);

// The render point of a node from lo to hi: its centre, or (Table I's "PC")
// the centroid of the edge roots, each placed by linear interpolation of the
// corner values; the centre where no edge has a finite root.
std::array<double, 3> node_centre(const std::array<double, 3>& lo, const std::array<double, 3>& hi);
std::array<double, 3> edge_root_centroid(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                                         const Corners& corner);

// Whether a point's gradient of length `gradient_length` predicts much less
// change across a node of size h than its corners show (`spread`), or is not
// finite: then f varies to second order there (crossing sheets, rays,
// singular points) and the normal is not to be trusted.
bool singular(double gradient_length, double h, double spread);

// Whether two gradients are (nearly) parallel, the sine of their angle below
// `parallel_sine`, or one vanishes: the curve f = g = 0 has no tangent there.
inline constexpr double parallel_sine = 0.1;
bool nearly_parallel(const std::array<double, 3>& a, const std::array<double, 3>& b);

// Pruning (Section II-A): a node without a sign change is a false positive
// when at least this many of its 26 neighbours are closer to the set and may
// hold it.
inline constexpr int false_positive_neighbours = 3;
inline bool false_positive(int closer_holding) { return closer_holding >= false_positive_neighbours; }

double closeness(Closeness kind, double value, double gradient_length);
// Closeness to a set of several functions' zeros: the largest of theirs, NaN
// if any is NaN (a NaN is never closer).
double set_closeness(std::span<const double> per_function);

// Whether the closed boxes [lo, hi] and `region` meet.
bool meets(const Box& region, const std::array<double, 3>& lo, const std::array<double, 3>& hi);

}  // namespace isocloud::runtime::rules
