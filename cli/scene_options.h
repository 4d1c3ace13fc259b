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
// --color-by, --clip, --clip-box.
void add_drawing_options(CLI::App& command, scene::Scene& scene);
// --contour FIELD, and for the latest --contour: --levels, --every,
// --contour-space, --contour-width, --contour-color (any of them before a
// --contour is refused). Each --contour starts a new one.
void add_contour_options(CLI::App& command, scene::Scene& scene);
// --depth, --test, --no-prune, --render-point, --closeness, --max-points, --backend; --threads for the session.
void add_run_options(CLI::App& command, scene::Run& run, int& threads);
// --backend alone, for the commands that evaluate without the engine.
void add_backend_option(CLI::App& command, codegen::Backend& backend);
// --size, --view, --look-from, --orthographic, --fov, --distance, --frame, --aa, --splat and the colours.
void add_view_options(CLI::App& command, scene::View& view);

// "X,Y,Z" with each coordinate a constant expression; `option` names it in errors.
std::array<double, 3> parse_point(const std::string& text, const std::string& option);

// The option values as `set NAME VALUE` would take them back, for the REPL's `show`.
std::string describe(const scene::Scene& scene, const scene::Run& run, const scene::View& view);

}  // namespace isocloud::cli
