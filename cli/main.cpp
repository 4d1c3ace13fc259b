// The isocloud program: subcommands over the library layers.
#include <algorithm>
#include <exception>
#include <iostream>

#include "arguments.h"
#include "commands.h"
#include "isocloud/codegen/kernel_cache.h"
#include "isocloud/parser/source.h"

int main(int argc, char** argv) {
  CLI::App app{"isocloud: implicit surfaces, from formula to point cloud and picture"};
  app.set_version_flag("--version", std::string("isocloud ") + ISOCLOUD_VERSION);
  app.require_subcommand(1);
  // Options of the whole program, given before or after the command.
  app.fallthrough();
  app.add_flag_callback("--no-cache", [] { isocloud::codegen::set_kernel_cache_enabled(false); },
                        "compile every kernel afresh, neither using nor filling the kernel cache "
                        "(also: ISOCLOUD_NO_CACHE=1)");
  isocloud::cli::add_eval_command(app);
  isocloud::cli::add_diff_command(app);
  isocloud::cli::add_print_command(app);
  isocloud::cli::add_list_command(app);
  isocloud::cli::add_compile_command(app);
  isocloud::cli::add_points_command(app);
  isocloud::cli::add_mesh_command(app);
  isocloud::cli::add_render_command(app);
  isocloud::cli::add_repl_command(app);
  isocloud::cli::add_view_command(app);
  try {
    // CLI11 takes a vector of arguments in reverse order.
    std::vector<std::string> words = isocloud::cli::protect_formulas(argc, argv);
    std::reverse(words.begin(), words.end());
    app.parse(words);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message (or the help); its own codes (105 to 114) become the 1 of every other error.
    return app.exit(e) == 0 ? 0 : 1;
  } catch (const isocloud::parser::FormulaError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "isocloud: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
