// isocloud print FORMULA: the simplified formula and the size of its DAG.
#include <iostream>
#include <memory>

#include "commands.h"
#include "scene_options.h"
#include "command_support.h"
#include "isocloud/ir/printer.h"
#include "isocloud/ir/tape.h"

namespace isocloud::cli {

void add_print_command(CLI::App& app) {
  auto options = std::make_shared<scene::SurfaceSource>();
  CLI::App* command = app.add_subcommand("print", "Print the simplified formula and its DAG node count");
  add_surface_options(*command, *options);
  command->callback([options] {
    scene::Session session = make_session();
    const scene::LoadedSurface& f = session.load(*options);
    ir::Graph& graph = session.graph();
    const ir::NodeId root = f.root;
    std::cout << ir::to_formula(graph, root) << "\n";
    std::cout << "# " << ir::reachable(graph, std::span<const ir::NodeId>(&root, 1)).size() << " DAG nodes\n";
  });
}

}  // namespace isocloud::cli
