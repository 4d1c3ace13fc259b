// isocloud eval FORMULA --at X,Y,Z [--grad]: the value (and gradient) at a point.
#include <iostream>
#include <memory>

#include "command_support.h"
#include "commands.h"
#include "isocloud/codegen/evaluator.h"
#include "scene_options.h"

namespace isocloud::cli {

namespace {

struct EvalOptions {
  scene::SurfaceSource formula;
  std::string at;
  bool gradient = false;
  // One point: interpreting it takes microseconds, compiling it milliseconds.
  codegen::Backend backend = codegen::Backend::Interpreter;
};

void run_eval(const EvalOptions& options) {
  scene::Session session = make_session();
  const scene::LoadedSurface& f = session.load(options.formula);
  const auto p = parse_point(options.at, "--at");
  const codegen::KernelSet kernels{.gradient = options.gradient, .interval = false, .mean_value = false};
  const auto evaluator = codegen::make_evaluator(session.graph(), f.root, kernels, options.backend);
  std::cout << format_value(evaluator->point(p[0], p[1], p[2])) << "\n";
  if (options.gradient) {
    double g[3];
    evaluator->gradient(p[0], p[1], p[2], g);
    std::cout << format_value(g[0]) << ", " << format_value(g[1]) << ", " << format_value(g[2]) << "\n";
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* command = app.add_subcommand("eval", "Evaluate a formula at a point");
  add_surface_options(*command, options->formula);
  command->add_option("--at", options->at, "the point, e.g. 0.3,0.2,0.1 (each may be an expression)")
      ->type_name("X,Y,Z")
      ->required();
  command->add_flag("--grad", options->gradient, "also print the gradient, as df/dx, df/dy, df/dz");
  add_backend_option(*command, options->backend);
  command->callback([options] { run_eval(*options); });
}

}  // namespace isocloud::cli
