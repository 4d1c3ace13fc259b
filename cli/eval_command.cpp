// isocloud eval FORMULA --at X,Y,Z [--grad]: the value (and gradient) at a point.
#include <iostream>
#include <memory>

#include "commands.h"
#include "formula_options.h"
#include "isocloud/ir/derivative.h"
#include "isocloud/ir/interpreter.h"

namespace isocloud::cli {

namespace {

struct EvalOptions {
  FormulaOptions formula;
  std::string at;
  bool gradient = false;
};

void run_eval(const EvalOptions& options) {
  LoadedFormula f = load(options.formula);
  const auto p = parse_point(options.at, "--at");
  std::cout << format_value(ir::evaluate(f.graph, f.root, p[0], p[1], p[2])) << "\n";
  if (options.gradient) {
    const ir::Gradient g = ir::gradient(f.graph, f.root);
    for (int i = 0; i < 3; ++i) {
      std::cout << (i ? ", " : "") << format_value(ir::evaluate(f.graph, g[i], p[0], p[1], p[2]));
    }
    std::cout << "\n";
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* command = app.add_subcommand("eval", "Evaluate a formula at a point");
  options->formula.add_to(*command);
  command->add_option("--at", options->at, "the point, e.g. 0.3,0.2,0.1 (each may be an expression)")
      ->type_name("X,Y,Z")
      ->required();
  command->add_flag("--grad", options->gradient, "also print the gradient, as df/dx, df/dy, df/dz");
  command->callback([options] { run_eval(*options); });
}

}  // namespace isocloud::cli
