// isocloud diff FORMULA --wrt ...: symbolic derivatives and curvature, printed
// one component per line in the formula language.
#include <iostream>
#include <memory>
#include <vector>

#include "commands.h"
#include "scene_options.h"
#include "derivatives.h"
#include "command_support.h"
#include "isocloud/ir/printer.h"
#include "isocloud/ir/tape.h"

namespace isocloud::cli {

namespace {

struct DiffOptions {
  scene::SurfaceSource formula;
  std::string wrt;
  bool nodes = false;
};

void run_diff(const DiffOptions& options) {
  scene::Session session = make_session();
  const scene::LoadedSurface& f = session.load(options.formula);
  ir::Graph& graph = session.graph();
  ir::Differentiator d(graph);
  const std::vector<DerivativeComponent> parts = derivative_components(d, f.root, options.wrt);
  std::vector<ir::NodeId> roots;
  for (const DerivativeComponent& c : parts) {
    std::cout << ir::to_formula(graph, c.node, " ");
    if (!c.label.empty()) std::cout << "  # " << c.label;
    std::cout << "\n";
    roots.push_back(c.node);
  }
  if (options.nodes) {
    roots.push_back(f.root);
    std::cout << "# " << ir::reachable(graph, roots).size() << " DAG nodes, with the formula itself\n";
  }
}

}  // namespace

void add_diff_command(CLI::App& app) {
  auto options = std::make_shared<DiffOptions>();
  CLI::App* command = app.add_subcommand("diff", "Differentiate a formula symbolically");
  add_surface_options(*command, options->formula);
  command->add_option("--wrt", options->wrt, "what to compute")
      ->check(CLI::IsMember({"x", "y", "z", "grad", "hessian", "gauss", "mean"}))
      ->required();
  command->add_flag("--nodes", options->nodes, "also print the size of the shared DAG of the results");
  command->callback([options] { run_diff(*options); });
}

}  // namespace isocloud::cli
