// isocloud render SURFACE -o out.png: formula to picture, the main job.
#include <iostream>
#include <memory>

#include "commands.h"
#include "engine_options.h"
#include "formula_options.h"
#include "isocloud/runtime/surface_compiler.h"
#include "render_settings.h"

namespace isocloud::cli {

namespace {

struct RenderCommandOptions {
  FormulaOptions formula;
  EngineSettings engine;
  RenderSettings render;
  std::string output;
};

void run_render(const RenderCommandOptions& o) {
  o.render.check();  // before the long part
  LoadedFormula f = load(o.formula);
  const runtime::EngineOptions options = engine_options(o.engine, f.surface.box);
  const auto surface = runtime::compile_surface(f.graph, f.root, *runtime::parse_exclusion_test(o.engine.test));
  const runtime::PointCloud cloud = run_engine(surface, options, "nothing written");
  if (cloud.points.empty()) std::cerr << "isocloud: warning: no points: the surface does not meet the box\n";
  const RenderSummary summary = render_to_file(f, cloud, options, o.render, o.output, o.engine.threads);
  std::cout << "isocloud: " << o.output << ": " << cloud.points.size() << " points, engine "
            << format_seconds(cloud.stats.seconds) << ", render " << format_seconds(summary.seconds);
  if (!o.render.color_by.empty()) std::cout << ", " << o.render.color_by << " saturates at +-" << summary.field_range;
  if (cloud.stats.stopped != runtime::StopReason::Finished)
    std::cout << "; stopped early: " << stop_reason_text(cloud.stats.stopped) << ", the cloud is partial";
  std::cout << "\n";
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderCommandOptions>();
  CLI::App* command = app.add_subcommand("render", "Render the surface's point cloud to an image (PNG, EXR, ...)");
  o->formula.add_to(*command);
  o->engine.add_to(*command);
  o->render.add_to(*command);
  command->add_option("-o,--output", o->output, "the image to write; its extension names the format")->required();
  command->callback([o] { run_render(*o); });
}

}  // namespace isocloud::cli
