#include "isocloud/scene/point_fields.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>


namespace isocloud::scene {

namespace {

constexpr std::size_t chunk = 4096;

// Calls `evaluate(first, count, x, y, z)` on the points in chunks, in parallel.
template <class Evaluate>
void over_points(const runtime::PointList& points, int threads, Evaluate&& evaluate) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::this_task_arena::max_concurrency());
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), chunk), [&](const auto& range) {
      std::vector<double> x, y, z;
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        x.push_back(points[i].position[0]);
        y.push_back(points[i].position[1]);
        z.push_back(points[i].position[2]);
      }
      evaluate(range.begin(), x.size(), x.data(), y.data(), z.data());
    });
  });
}

}  // namespace

std::vector<float> evaluate_at_points(ir::Graph& graph, ir::NodeId expression, const runtime::PointList& points,
                                      codegen::Backend backend, int threads) {
  const auto evaluator = codegen::make_evaluator(graph, expression, {.gradient = false, .interval = false, .mean_value = false}, backend);
  return evaluate_at_points(*evaluator, points, threads);
}

std::vector<float> evaluate_at_points(const codegen::Evaluator& expression, const runtime::PointList& points, int threads) {
  std::vector<float> field(points.size());
  over_points(points, threads, [&](std::size_t first, std::size_t n, const double* x, const double* y, const double* z) {
    std::vector<double> out(n);
    expression.batch(n, x, y, z, out.data());
    for (std::size_t i = 0; i < n; ++i) field[first + i] = static_cast<float>(out[i]);
  });
  return field;
}

double symmetric_range(const std::vector<float>& field) {
  std::vector<float> magnitude;
  magnitude.reserve(field.size());
  for (float v : field) {
    if (std::isfinite(v)) magnitude.push_back(std::fabs(v));
  }
  if (magnitude.empty()) return 1;
  const auto at = magnitude.begin() + static_cast<std::ptrdiff_t>(0.98 * static_cast<double>(magnitude.size() - 1));
  std::nth_element(magnitude.begin(), at, magnitude.end());
  return *at > 0 ? *at : 1;
}

std::vector<render::Mark> clip_marks(ir::Graph& graph, const Clipping& clipping, const runtime::PointList& points, double band,
                                     codegen::Backend backend, int threads) {
  std::shared_ptr<const codegen::Evaluator> surface;
  if (clipping.surface)
    surface = codegen::make_evaluator(graph, *clipping.surface, {.gradient = true, .interval = false, .mean_value = false}, backend);
  return clip_marks(surface.get(), clipping.box, points, band, threads);
}

std::vector<render::Mark> clip_marks(const codegen::Evaluator* surface, const std::optional<runtime::Box>& box,
                                     const runtime::PointList& points, double band, int threads) {
  std::vector<render::Mark> marks(points.size(), render::Mark::Shown);
  if (box) {
    const runtime::Box& b = *box;
    for (std::size_t i = 0; i < points.size(); ++i) {
      for (std::size_t a = 0; a < 3; ++a) {
        const double v = points[i].position[a];
        if (!(v >= b.lo[a] && v <= b.hi[a])) marks[i] = render::Mark::Hidden;
      }
    }
  }
  if (surface == nullptr) return marks;
  over_points(points, threads, [&](std::size_t first, std::size_t n, const double* x, const double* y, const double* z) {
    std::vector<double> value(n), gx(n), gy(n), gz(n);
    surface->gradient_batch(n, x, y, z, value.data(), gx.data(), gy.data(), gz.data());
    for (std::size_t i = 0; i < n; ++i) {
      render::Mark& m = marks[first + i];
      if (m == render::Mark::Hidden) continue;
      if (!(value[i] <= 0)) {
        m = render::Mark::Hidden;
      } else if (-value[i] <= band * std::hypot(gx[i], gy[i], gz[i])) {
        m = render::Mark::Cut;
      }
    }
  });
  return marks;
}

}  // namespace isocloud::scene
