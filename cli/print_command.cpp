// isocloud print FORMULA: the simplified formula and the size of its DAG.
#include <iostream>
#include <memory>

#include "commands.h"
#include "formula_options.h"
#include "isocloud/ir/printer.h"
#include "isocloud/ir/tape.h"

namespace isocloud::cli {

void add_print_command(CLI::App& app) {
  auto options = std::make_shared<FormulaOptions>();
  CLI::App* command = app.add_subcommand("print", "Print the simplified formula and its DAG node count");
  options->add_to(*command);
  command->callback([options] {
    LoadedFormula f = load(*options);
    const ir::NodeId root = f.root;
    std::cout << ir::to_formula(f.graph, root) << "\n";
    std::cout << "# " << ir::reachable(f.graph, std::span<const ir::NodeId>(&root, 1)).size() << " DAG nodes\n";
  });
}

}  // namespace isocloud::cli
