// The one pipeline every front end runs (the CLI's commands, the REPL, the
// benchmarks, the web viewer): load -> compile -> cloud -> image, each stage
// memoised, so that a changed view re-renders the kept cloud and a changed
// parameter recompiles only the functions it changes.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>

#include "isocloud/ir/graph.h"
#include "isocloud/parser/library.h"
#include "isocloud/render/image.h"
#include "isocloud/render/mesh_image.h"
#include "isocloud/render/raycast.h"
#include "isocloud/render/renderer.h"
#include "isocloud/runtime/engine.h"
#include "isocloud/runtime/mesh.h"
#include "isocloud/scene/hash.h"

namespace isocloud::scene {

struct HitFields;

// Thrown when a stage stops because the cancel flag was set; nothing of it is kept.
struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("cancelled") {}
};

// The long stages that report progress.
enum class Stage { Subdivide, Raycast };

struct LoadedSurface {
  parser::Surface surface;
  ir::NodeId root;
  ir::NodeId plotted;  // what the engine draws: root with its divisions cleared (ir/sign_form.h)
};

struct CloudResult {
  const runtime::PointCloud& cloud;
  runtime::Box box;  // the box it was computed in
  bool reused;       // memoised: no engine ran
};

// A colour field's value at each point of a cloud (NaN off the first
// surface), with the value drawn fully saturated.
struct FieldResult {
  const std::vector<float>& values;
  double range;
};

struct ImageResult {
  const render::Image& image;
  const runtime::PointCloud& cloud;
  bool cloud_reused;
  double seconds;      // rendering (ray casting included), this call, compiling not (0 when the image itself was reused)
  double field_range;  // where the scene colours by a field: the value drawn fully saturated
  // Ray cast (View::renderer): the rays' work, summed over the passes. The
  // cloud is then the coarse one the camera was framed on (ray_framing_depth),
  // kept apart from the cloud that cloud() keeps.
  std::optional<render::RayStats> rays;
};

// The depth of the cloud a ray-cast image frames (Framing::Points), at most
// the run's: coarse, since it only places the camera (and the interval test
// makes it, whatever the run's).
inline constexpr int ray_framing_depth = 7;

class Session {
 public:
  // `threads`: how many threads every stage runs on (0: all cores); the
  // stages share oneTBB's one pool of worker threads.
  explicit Session(parser::SurfaceLibrary library, int threads = 0);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // Called with the fraction done of long stages, from one thread at a time.
  void set_progress(std::function<void(Stage, double)> progress);
  // Polled by long stages; when it is set they stop and throw Cancelled.
  void set_cancel_flag(const std::atomic<bool>* flag);

  const parser::SurfaceLibrary& library() const;
  ir::Graph& graph();
  int threads() const;
  // A new thread count (0: all cores); what is kept stays.
  void set_threads(int threads);

  // Each stage throws parser::FormulaError (positioned) or std::runtime_error
  // for what cannot be done, and Cancelled; a failed stage changes nothing kept.
  // The references returned stay valid until a later call computes a new
  // cloud (or image); one session is used from one thread at a time.
  const LoadedSurface& load(const SurfaceSource& source);
  // f's evaluators for the engine, compiled once per test and back end.
  const runtime::SurfaceFunctions& functions(ir::NodeId f, runtime::ExclusionTest test, codegen::Backend backend);
  // The scene's box: its own, or the first surface's; where that is the box
  // of a surface the formula names (@name), widened so that the formula's
  // zero set is not cut off (box_fitting.h), with the run's functions.
  runtime::Box box_of(const Scene& scene, const Run& run = {});
  // A run on a region (Run::region) resumes the octree of the kept
  // whole-box cloud where it can (a deeper run of the same one-surface
  // geometry and box), and is kept apart from it, so that the next region
  // can resume it too.
  CloudResult cloud(const Scene& scene, const Run& run);
  // The cloud computed again, neither taken from nor kept in the memo (for benchmarks).
  runtime::PointCloud fresh_cloud(const Scene& scene, const Run& run);
  ImageResult image(const Scene& scene, const Run& run, const View& view);
  // The points of the scene's contours on its cloud (contour_nodes.h), of
  // kind Contour with object the contour's index, in the scene's order; the
  // cloud is computed (or reused) as cloud() does.
  runtime::PointList contour_points(const Scene& scene, const Run& run);
  // The levels each contour of the scene was drawn at on cloud(scene, run):
  // its own, or those chosen on that cloud (Contour).
  std::vector<std::vector<double>> drawn_levels(const Scene& scene, const Run& run);
  // The scene's colour field (Scene::color_by) at each point of cloud(scene, run).
  FieldResult color_field(const Scene& scene, const Run& run);
  // The triangle mesh of the scene's first surface (runtime/mesh.h) in
  // box_of(scene, run) at run.depth, streamed to `sink` slab by slab;
  // nothing is kept. `thicken` > 0 makes rays tubes and isolated points
  // spheres of that radius. Throws Cancelled when stopped, and
  // std::runtime_error where the run ran out of its point budget.
  runtime::MeshStats mesh(const Scene& scene, const Run& run, double thicken, runtime::MeshSink& sink);
  // A mesh drawn with its edges (render/mesh_image.h), framed and lit as
  // image() frames and lights the scene's cloud.
  render::Image mesh_image(const Scene& scene, const Run& run, const View& view, const runtime::MeshBuffer& mesh);
  // The last whole-box cloud cloud() computed, if any (not a region's, nor a ray-cast image's coarse one).
  std::optional<CloudResult> kept_cloud() const;

 private:
  struct Drawn {
    Scene scene;
    Run run;
    std::vector<render::Mark> marks;
    std::vector<float> field;
    double field_range;
    runtime::PointList points;  // exploded: the cloud's points, then the moved copies; else empty (the cloud's)
    std::vector<render::ContourLines> contours;  // one per scene contour, its levels chosen
  };
  // g of each contour, parsed now so that a bad formula fails before the long stages.
  std::vector<ir::NodeId> contour_fields(const Scene& scene);
  std::vector<render::ContourLines> contour_lines(const Scene& scene, const Run& run, const CloudResult& cloud);
  const Drawn& drawn(const Scene& scene, const Run& run, const CloudResult& cloud);
  ImageResult ray_cast_image(const Scene& scene, const Run& run, const View& view);
  // cloud(), memoised in its own slot for ray-cast images' coarse clouds
  // (`framing`), so that they do not take the place of the kept cloud.
  CloudResult memoised_cloud(bool framing, const Scene& scene, const Run& run);
  // f's evaluator for ray casting (point, gradient and ray kernels), compiled once per back end.
  std::shared_ptr<const codegen::Evaluator> ray_evaluator(ir::NodeId f, codegen::Backend backend);
  render::RenderOptions render_options(const Scene& scene, const View& view, const Drawn& drawn);
  HitFields hit_fields(const Scene& scene, const Run& run, const CloudResult& cloud);
  const runtime::KeptOctree* resumable_octree(const Scene& scene, const Run& run, const runtime::Box& box) const;
  // The engine's options for a run in `box`, with the session's threads, cancel flag and progress.
  runtime::EngineOptions engine_options(const Run& run, const runtime::Box& box) const;
  // The scene's cloud in `box` (box_of's, fitted once by the caller).
  runtime::PointCloud generate_cloud(const Scene& scene, const Run& run, const runtime::Box& box);

  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace isocloud::scene
