// isocloud render SURFACE -o out.png: formula to picture, the main job.
#include <chrono>
#include <iostream>
#include <memory>

#include "command_support.h"
#include "commands.h"
#include "interruptible.h"
#include "intersection_check.h"
#include "isocloud/render/image.h"
#include "scene_options.h"

namespace isocloud::cli {

namespace {

struct RenderCommandOptions : ImageRequest {
  std::string output;
};

void run_render(const RenderCommandOptions& o) {
  check_scene(o.scene);
  scene::Session session = make_session(o.threads);
  const scene::ImageResult result =
      interruptible(session, "nothing written", [&](scene::Session& s) { return s.image(o.scene, o.run, o.view); });
  if (!result.rays) check_intersections(session, o.scene, o.run, *session.kept_cloud(), std::cerr);
  const runtime::PointCloud& cloud = result.cloud;
  if (cloud.points.empty()) std::cerr << "isocloud: warning: no points: the surface does not meet the box\n";
  const auto start = std::chrono::steady_clock::now();
  render::write_image(result.image, o.output);
  const double writing = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The summary goes to stderr where the image goes to stdout.
  std::ostream& said = o.output == "-" ? std::cerr : std::cout;
  said << "isocloud: " << o.output << ": ";
  if (result.rays) {
    said << ray_stats_text(*result.rays) << ", ray cast in " << format_seconds(result.seconds + writing);
  } else {
    said << cloud.points.size() << " points, engine " << format_seconds(cloud.stats.seconds) << ", render "
         << format_seconds(result.seconds + writing);
  }
  said << ", " << compile_text();
  if (o.scene.color_by) said << ", " << o.scene.color_by->text << " saturates at +-" << result.field_range;
  if (!result.rays && cloud.stats.stopped != runtime::StopReason::Finished)
    said << "; stopped early: " << stop_reason_text(cloud.stats.stopped) << ", the cloud is partial";
  said << "\n";
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderCommandOptions>();
  CLI::App* command = app.add_subcommand("render", "Render the surface's point cloud to an image (PNG, EXR, ...)");
  add_image_request_options(*command, *o);
  command->add_option("-o,--output", o->output, "the image to write; its extension names the format (- for PNG on standard output)")->required();
  command->callback([o] { run_render(*o); });
}

}  // namespace isocloud::cli
