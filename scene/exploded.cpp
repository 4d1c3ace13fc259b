#include "exploded.h"

#include <cmath>

#include "isocloud/ir/derivative.h"
#include "isocloud/scene/point_fields.h"

namespace isocloud::scene {

namespace {

// The unit vector along the mean of the unit gradients of `f` at the points
// (those where the gradient is zero or undefined left out); zero if none.
std::array<double, 3> mean_unit_gradient(ir::Graph& graph, ir::NodeId f, const runtime::PointList& points,
                                         codegen::Backend backend, int threads) {
  const ir::Gradient g = ir::gradient(graph, f);
  std::array<std::vector<float>, 3> components;
  for (std::size_t a = 0; a < 3; ++a) components[a] = evaluate_at_points(graph, g[a], points, backend, threads);
  std::array<double, 3> sum{};
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double length = std::hypot(components[0][i], components[1][i], components[2][i]);
    if (!(length > 0) || !std::isfinite(length)) continue;
    for (std::size_t a = 0; a < 3; ++a) sum[a] += components[a][i] / length;
  }
  const double length = std::hypot(sum[0], sum[1], sum[2]);
  if (!(length > 0)) return {0, 0, 0};
  return {sum[0] / length, sum[1] / length, sum[2] / length};
}

runtime::PointList points_marked(const runtime::PointList& points, const std::vector<render::Mark>& marks, render::Mark mark) {
  runtime::PointList chosen;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (marks[i] == mark) chosen.push_back(points[i]);
  }
  return chosen;
}

}  // namespace

ExplodedSide explode_side(ir::Graph& graph, ir::NodeId clip, const std::optional<runtime::Box>& clip_box,
                          const runtime::PointList& points, const std::vector<render::Mark>& kept, double band,
                          double distance, codegen::Backend backend, int threads) {
  // The hidden side is what the negated clip keeps.
  const std::vector<render::Mark> hidden = clip_marks(graph, {graph.neg(clip), clip_box}, points, band, backend, threads);
  ExplodedSide side;
  runtime::PointList cut = points_marked(points, kept, render::Mark::Cut);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (hidden[i] == render::Mark::Hidden) continue;
    side.points.push_back(points[i]);
    side.from.push_back(i);
    side.marks.push_back(hidden[i]);
    if (hidden[i] == render::Mark::Cut) cut.push_back(points[i]);
  }
  std::array<double, 3> direction = mean_unit_gradient(graph, clip, cut, backend, threads);
  if (direction == std::array<double, 3>{0, 0, 0}) direction = mean_unit_gradient(graph, clip, side.points, backend, threads);
  for (std::size_t a = 0; a < 3; ++a) side.shift[a] = distance * direction[a];
  for (runtime::CloudPoint& p : side.points) {
    for (std::size_t a = 0; a < 3; ++a) p.position[a] = static_cast<float>(p.position[a] + side.shift[a]);
  }
  return side;
}

}  // namespace isocloud::scene
