// The mesh stage of a Session: the first surface's engine functions, run
// slab by slab by the mesher (runtime/mesh.h) straight into the caller's sink.
#include "isocloud/scene/session.h"

#include "session_state.h"

namespace isocloud::scene {

runtime::MeshStats Session::mesh(const Scene& scene, const Run& run, double thicken, runtime::MeshSink& sink) {
  if (scene.surfaces.empty()) throw std::invalid_argument("a mesh needs a surface");
  const runtime::SurfaceFunctions& f = functions(load(scene.surfaces.front()).plotted, run.test, run.backend);
  runtime::MeshOptions options;
  options.engine = engine_options(run, box_of(scene, run));
  options.thicken = thicken;
  const runtime::MeshStats stats = runtime::mesh_surface(f, options, sink);
  if (stats.stopped == runtime::StopReason::Cancelled) throw Cancelled();
  if (stats.stopped == runtime::StopReason::PointBudget)
    throw std::runtime_error("two layers of nodes of the mesh hold more than the point budget (" + std::to_string(run.max_points) +
                             " points, at most 4 million a slab); lower --depth or mesh a smaller --box");
  return stats;
}

render::Image Session::mesh_image(const Scene& scene, const Run& run, const View& view, const runtime::MeshBuffer& mesh) {
  render::MeshImageOptions options;
  options.view = camera_of(view, load(scene.surfaces.front()).surface.view);
  options.view.width = view.width, options.view.height = view.height;
  options.shading = shading_of(view);
  options.box = render::framed_box(mesh, box_of(scene, run), run.depth, view.framing);
  options.threads = state_->threads;
  return render::draw_mesh(mesh, options);
}

}  // namespace isocloud::scene
