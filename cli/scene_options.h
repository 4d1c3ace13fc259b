// The command-line options of the scene values, shared by the commands and
// the REPL's `set`. Each option is parsed once, as CLI11 reads it, into the
// typed field of a scene::Scene, Run or View; a bad value throws
// parser::FormulaError (with its position) or std::runtime_error.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "isocloud/scene/hash.h"

namespace isocloud::cli {

// FORMULA (a formula, a surface name or a .surf file) and -D NAME=VALUE.
void add_surface_options(CLI::App& command, scene::SurfaceSource& surface);
// --box.
void add_box_option(CLI::App& command, scene::Scene& scene);
// --region BOX and --half-space (repeatable): only the nodes meeting them (scene::Run).
void add_region_option(CLI::App& command, scene::Run& run);
// --color-by FIELD alone (add_drawing_options has it with the rest).
void add_color_by_option(CLI::App& command, scene::Scene& scene);
// --intersect G (repeatable: each a new surface and its curve with the first;
// no -D applies to G) and --show (draw those surfaces too). Add them after
// add_surface_options: they append to scene.surfaces, moving the first
// surface that add_surface_options bound, and CLI11 stores options in the
// order they were added.
void add_curve_options(CLI::App& command, scene::Scene& scene);
// --color-by, --clip, --clip-box, --explode.
void add_drawing_options(CLI::App& command, scene::Scene& scene);
// --contour FIELD, and for the latest --contour: --levels, --every,
// --contour-space, --contour-width, --contour-color (any of them before a
// --contour is refused). Each --contour starts a new one.
void add_contour_options(CLI::App& command, scene::Scene& scene);
// --depth, --test, --no-prune, --render-point, --closeness, --max-points, --backend; --threads for the session.
void add_run_options(CLI::App& command, scene::Run& run, int& threads);
// --backend alone, for the commands that evaluate without the engine.
void add_backend_option(CLI::App& command, codegen::Backend& backend);
// --size, --view, --look-from, --orthographic, --fov, --distance, --frame, --aa, --splat and the colours
// (--front, --back, --singular, --curve-color, --show-front, --show-back, --background).
void add_view_options(CLI::App& command, scene::View& view);

// A box as --box takes it: x0,x1,y0,y1,z0,z1.
std::string box_text(const runtime::Box& box);

// "X,Y,Z" with each coordinate a constant expression; `option` names it in errors.
std::array<double, 3> parse_point(const std::string& text, const std::string& option);

// Refuses a scene the options cannot describe alone (--explode without --clip).
void check_scene(const scene::Scene& scene);

// What `isocloud render` draws, apart from where it writes it, parsed
// from the same options by the command and by the viewer's server (GET /render.png).
struct ImageRequest {
  scene::Scene scene = scene::scene_of({});
  scene::Run run;
  scene::View view;
  int threads = 0;
};
// The surface, curve, box, run, drawing, contour and view options.
void add_image_request_options(CLI::App& command, ImageRequest& request);

// The option values as `set NAME VALUE` would take them back, for the REPL's `show`.
std::string describe(const scene::Scene& scene, const scene::Run& run, const scene::View& view);

}  // namespace isocloud::cli
