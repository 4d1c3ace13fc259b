// The plotting nodes' polygons, for contours in object space (the paper's
// Section V, Fig. 14): the roots of f on each surface point's node edges,
// and a contour field g at them.
#pragma once

#include <cstdint>
#include <vector>

#include "isocloud/render/contours.h"
#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/surface_functions.h"

namespace isocloud::scene {

// What is needed to rebuild the polygons of a cloud's plotting nodes: the
// lattice (the engine box: cells of side largest side * 2^-depth from its lo
// corner), f, and g. The callables are called from several threads at once.
struct NodeLattice {
  runtime::Box box;
  runtime::PointBatch f;
  runtime::PointBatch g;
  int threads = 0;  // 0: all cores
};

// Per point, g over its node's polygon (the vertices: f's roots on the
// node's sign-change edges, by linear interpolation): the least-squares
// linear model about the point in the plane normal to its normal, and g's
// least and greatest value at the vertices. Points that are not surface
// points, or whose polygon has no vertex where g is defined, get NaN.
std::vector<render::NodeField> node_fields(const runtime::PointList& points, const NodeLattice& lattice);

// One point per surface point and level its polygon straddles (min <= c <=
// max over the vertices), of kind Contour and the given object: the
// midpoint of the level's crossings of the polygon's edges (g interpolated
// linearly along each), with the surface point's normal, flags and depth.
// In the cloud's order, levels in the given order within a node.
runtime::PointList contour_points(const runtime::PointList& points, const NodeLattice& lattice, const std::vector<double>& levels,
                                  std::uint8_t object);

}  // namespace isocloud::scene
