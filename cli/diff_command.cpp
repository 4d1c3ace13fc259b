// isocloud diff FORMULA --wrt ...: symbolic derivatives and curvature, printed
// one component per line in the formula language.
#include <iostream>
#include <map>
#include <memory>
#include <vector>

#include "commands.h"
#include "formula_options.h"
#include "isocloud/ir/curvature.h"
#include "isocloud/ir/printer.h"
#include "isocloud/ir/tape.h"

namespace isocloud::cli {

namespace {

struct DiffOptions {
  FormulaOptions formula;
  std::string wrt;
  bool nodes = false;
};

struct Component {
  ir::NodeId node;
  std::string label;  // empty for a single result
};

std::vector<Component> components(ir::Differentiator& d, ir::NodeId f, const std::string& wrt) {
  const char* axes = "xyz";
  if (wrt.size() == 1) return {{d.derivative(f, static_cast<ir::Var>(wrt[0] - 'x')), ""}};
  if (wrt == "gauss") return {{ir::gaussian_curvature(d, f), ""}};
  if (wrt == "mean") return {{ir::mean_curvature(d, f), ""}};
  std::vector<Component> out;
  if (wrt == "grad") {
    const ir::Gradient g = d.gradient(f);
    for (int i = 0; i < 3; ++i) out.push_back({g[i], std::string("df/d") + axes[i]});
  } else {
    const ir::Hessian h = d.hessian(f);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) out.push_back({h[i][j], std::string("d2f/d") + axes[i] + "d" + axes[j]});
    }
  }
  return out;
}

void run_diff(const DiffOptions& options) {
  LoadedFormula f = load(options.formula);
  ir::Differentiator d(f.graph);
  const std::vector<Component> parts = components(d, f.root, options.wrt);
  std::vector<ir::NodeId> roots;
  for (const Component& c : parts) {
    std::cout << ir::to_formula(f.graph, c.node, " ");
    if (!c.label.empty()) std::cout << "  # " << c.label;
    std::cout << "\n";
    roots.push_back(c.node);
  }
  if (options.nodes) {
    roots.push_back(f.root);
    std::cout << "# " << ir::reachable(f.graph, roots).size() << " DAG nodes, with the formula itself\n";
  }
}

}  // namespace

void add_diff_command(CLI::App& app) {
  auto options = std::make_shared<DiffOptions>();
  CLI::App* command = app.add_subcommand("diff", "Differentiate a formula symbolically");
  options->formula.add_to(*command);
  command->add_option("--wrt", options->wrt, "what to compute")
      ->check(CLI::IsMember({"x", "y", "z", "grad", "hessian", "gauss", "mean"}))
      ->required();
  command->add_flag("--nodes", options->nodes, "also print the size of the shared DAG of the results");
  command->callback([options] { run_diff(*options); });
}

}  // namespace isocloud::cli
