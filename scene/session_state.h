// What a Session keeps between calls, and the helpers its stages share
// (session.cpp: loading, compiling, clouds, drawing, images;
// session_raycast.cpp: ray-cast images). Internal to scene/.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <tuple>
#include <unordered_map>
#include <utility>

#include <tbb/task_arena.h>

#include "isocloud/scene/session.h"

namespace isocloud::scene {

struct Session::State {
  State(parser::SurfaceLibrary l, int t) : library(std::move(l)), threads(pool_size(t)) {}

  static int pool_size(int t) { return t > 0 ? t : tbb::this_task_arena::max_concurrency(); }

  struct KeptCloud {
    Scene geometry;
    Run run;
    runtime::Box box;
    runtime::PointCloud cloud;
  };
  std::optional<Drawn> drawn;
  struct KeptImage {
    Scene scene;
    Run run;
    View view;
    render::Image image;
    double field_range;
    std::optional<render::RayStats> rays;
  };
  using FunctionsKey = std::tuple<ir::NodeId, runtime::ExclusionTest, codegen::Backend>;

  parser::SurfaceLibrary library;
  int threads;
  ir::Graph graph;
  std::function<void(Stage, double)> progress;
  const std::atomic<bool>* cancel = nullptr;
  std::unordered_map<SurfaceSource, LoadedSurface> loaded;
  std::map<FunctionsKey, runtime::SurfaceFunctions> compiled;
  std::map<std::pair<ir::NodeId, codegen::Backend>, std::shared_ptr<const codegen::Evaluator>> ray_evaluators;
  std::optional<KeptCloud> cloud;  // one: clouds are large
  std::optional<KeptCloud> framing_cloud;  // the coarse cloud a ray-cast image was framed on
  std::optional<KeptCloud> region_cloud;   // the last cloud of a run on a region (Run::region)
  std::optional<KeptImage> image;
};

double largest_side(const runtime::Box& box);
// The camera and the shading of a view, the surface's view filling what it leaves open.
render::ViewOptions camera_of(const View& v, const parser::View& surface_view);
render::Shading shading_of(const View& v);
double seconds_since(std::chrono::steady_clock::time_point start);

// gauss, mean (of the surface f), or a formula in x, y and z, which may name
// library surfaces (@name).
ir::NodeId field_expression(ir::Graph& graph, const parser::SurfaceLibrary& library, ir::NodeId f, const Expression& field);

}  // namespace isocloud::scene
