// isocloud mesh SURFACE --depth D -o out.{ply,obj,stl}: a triangle mesh of
// the surface, with its rays as polylines and isolated points as points, or
// thickened into tubes and spheres (docs/mesh.md).
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "command_support.h"
#include "commands.h"
#include "interruptible.h"
#include "isocloud/codegen/output_file.h"
#include "isocloud/render/image.h"
#include "isocloud/runtime/mesh_files.h"
#include "scene_options.h"

namespace isocloud::cli {

namespace {

struct MeshCommandOptions {
  scene::Scene scene = scene::scene_of({});
  scene::Run run;
  int threads = 0;
  std::string output;
  double thicken = 0;
  std::string stats;
  std::string image;
  scene::View view;
};

// Both the file and, for --image, the mesh kept to draw it.
struct BothSinks final : runtime::MeshSink {
  runtime::MeshSink& file;
  runtime::MeshBuffer* kept;
  BothSinks(runtime::MeshSink& f, runtime::MeshBuffer* k) : file(f), kept(k) {}
  void vertex(const runtime::MeshVertex& v) override { file.vertex(v), kept ? kept->vertex(v) : void(); }
  void triangle(const std::array<std::uint32_t, 3>& v) override { file.triangle(v), kept ? kept->triangle(v) : void(); }
  void line(std::span<const std::uint32_t> v, runtime::MeshEdgeKind kind) override { file.line(v, kind), kept ? kept->line(v, kind) : void(); }
  void point(std::uint32_t v) override { file.point(v), kept ? kept->point(v) : void(); }
};

// A mesh with no triangle of the surface is refused, whatever lines or
// points it has: the file would hold no surface.
void refuse_empty(const runtime::MeshStats& stats, const runtime::Box& box) {
  if (stats.surface_triangles > 0) return;
  std::ostringstream why;
  why << "f changes sign nowhere in the box " << box_text(box) << " at this depth";
  if (stats.mesh_nodes > 0) why << " but at " << stats.mesh_nodes << " nodes on the box's faces, too few for a triangle";
  why << ": there is no surface to mesh";
  if (stats.line_nodes > 0) why << " (f touches zero without changing sign at " << stats.line_nodes << " nodes: `isocloud points` shows them)";
  throw std::runtime_error(why.str());
}

nlohmann::json stats_json(const runtime::MeshStats& s) {
  return {{"vertices", s.vertices},           {"triangles", s.triangles},   {"crossing_edges", s.crossing_edges},
          {"polylines", s.lines},             {"line_segments", s.line_segments}, {"isolated_points", s.isolated_points},
          {"unmeshed_points", s.unmeshed_points},  {"surface_triangles", s.surface_triangles},   {"tubes", s.tubes},           {"spheres", s.spheres},
          {"mesh_nodes", s.mesh_nodes},       {"line_nodes", s.line_nodes}, {"engine_seconds", s.engine_seconds},
          {"seconds", s.seconds}};
}

std::string summary(const runtime::MeshStats& s, double thicken) {
  std::ostringstream out;
  out << s.vertices << " vertices, " << s.triangles << " triangles, " << s.crossing_edges << " crossing edges";
  if (thicken > 0) {
    out << "; thickened to radius " << thicken << ": " << s.tubes << " lines into tubes, " << s.spheres << " points into spheres";
  } else {
    out << ", " << s.lines << " polylines (" << s.line_segments << " segments), " << s.isolated_points << " isolated points";
  }
  if (s.unmeshed_points > 0) out << ", " << s.unmeshed_points << " points neither meshed nor on a line (flagged unmeshed)";
  out << "; mesh " << format_seconds(s.seconds) << " (engine " << format_seconds(s.engine_seconds) << ")";
  return out.str();
}

void run_mesh(const MeshCommandOptions& o) {
  if (!o.stats.empty()) refuse_same_output("-o", o.output, "--stats", o.stats);
  if (!o.image.empty()) refuse_same_output("-o", o.output, "--image", o.image);
  if (o.scene.surfaces.size() != 1) throw std::runtime_error("isocloud mesh takes one surface");
  const runtime::MeshFormat format = runtime::mesh_format_of(o.output);
  runtime::MeshFile file(o.output, format);
  std::optional<codegen::OutputFile> stats_file;
  if (!o.stats.empty()) stats_file.emplace(o.stats);
  scene::Session session = make_session(o.threads);
  const runtime::Box box = session.box_of(o.scene, o.run);
  runtime::MeshBuffer kept;
  BothSinks sinks(file, o.image.empty() ? nullptr : &kept);
  const runtime::MeshStats stats =
      interruptible(session, "nothing written", [&](scene::Session& s) { return s.mesh(o.scene, o.run, o.thicken, sinks); });
  refuse_empty(stats, box);
  if (!o.image.empty()) render::write_image(session.mesh_image(o.scene, o.run, o.view, kept), o.image);
  if (stats_file) stats_file->write(stats_json(stats).dump(2) + "\n");
  file.commit();
  if (stats_file) stats_file->commit();
  std::cout << "isocloud: " << o.output << ": " << summary(stats, o.thicken) << ", " << compile_text() << "\n";
  if (file.dropped_lines() + file.dropped_points() > 0) {
    std::cerr << "isocloud: warning: STL holds triangles only: " << file.dropped_lines() << " lines (polylines and crossing edges) and "
              << file.dropped_points() << " points are not in it";
    if (o.thicken == 0 && stats.lines + stats.isolated_points > 0) std::cerr << " (--thicken R makes polylines tubes and isolated points spheres)";
    std::cerr << "\n";
  }
}

}  // namespace

void add_mesh_command(CLI::App& app) {
  auto o = std::make_shared<MeshCommandOptions>();
  CLI::App* command = app.add_subcommand("mesh", "Mesh the surface into triangles (PLY, OBJ, STL), keeping its rays and points");
  add_surface_options(*command, o->scene.surfaces.front());
  add_box_option(*command, o->scene);
  add_run_options(*command, o->run, o->threads);
  command->add_option("-o,--output", o->output, "the mesh to write; its extension names the format: .ply, .obj or .stl")->required();
  command->add_option("--thicken", o->thicken, "make rays tubes and isolated points spheres of this radius, for printing")
      ->type_name("R")
      ->check(CLI::PositiveNumber);
  command->add_option("--image", o->image, "also draw the mesh with its edges to this image (PNG, ...); holds the mesh in memory")
      ->type_name("FILE");
  add_view_options(*command, o->view);
  command->add_option("--stats", o->stats, "also write statistics as JSON (- for standard output)")->type_name("FILE");
  command->callback([o] { run_mesh(*o); });
}

}  // namespace isocloud::cli
