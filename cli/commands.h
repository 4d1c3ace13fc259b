// The subcommands of the isocloud program. Each add_* function registers one
// subcommand with its options and the callback that runs it.
#pragma once

#include <ostream>

#include <CLI/CLI.hpp>

namespace isocloud::cli {

void add_eval_command(CLI::App& app);
void add_diff_command(CLI::App& app);
void add_print_command(CLI::App& app);
void add_list_command(CLI::App& app);
void add_compile_command(CLI::App& app);
void add_points_command(CLI::App& app);
void add_mesh_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_repl_command(CLI::App& app);
void add_view_command(CLI::App& app);

// The named surfaces with their titles (and descriptions), as `list` prints them.
void list_surfaces(std::ostream& out, bool verbose);

}  // namespace isocloud::cli
