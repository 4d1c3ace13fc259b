#include "isocloud/render/renderer.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <tbb/task_arena.h>
#include <unistd.h>

#include "isocloud/render/frame_buffer.h"
#include "isocloud/render/splatting.h"

namespace isocloud::render {

std::size_t picture_memory_bytes(int width, int height) {
  // The frame, its contour marks, and ray casting's hits by pixel.
  const std::size_t frame = sizeof(FrameBuffer::Entry) + sizeof(std::uint8_t) + sizeof(runtime::CloudPoint);
  const std::size_t image = 5 * sizeof(float);  // RGBA and depth
  return static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * (frame + 2 * image);
}

void check_picture_memory(int width, int height) {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return;
  const double have = static_cast<double>(pages) * static_cast<double>(page);
  const double need = static_cast<double>(picture_memory_bytes(width, height));
  if (need <= 0.75 * have) return;
  char text[160];
  std::snprintf(text, sizeof text, "a %dx%d picture needs about %.1f GB of memory, more than three quarters of this machine's %.1f GB",
                width, height, need / 1e9, have / 1e9);
  throw std::runtime_error(text);
}

namespace {

// Sub-pixel offsets for the passes: one per cell of a grid over the pixel,
// placed at random within it (a fixed seed: the same image every run).
std::vector<std::array<double, 2>> jitter_offsets(int passes) {
  if (passes == 1) return {{0, 0}};
  const int grid = static_cast<int>(std::ceil(std::sqrt(passes)));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> within(0, 1);
  std::vector<std::array<double, 2>> offsets;
  for (int k = 0; k < passes; ++k) {
    const int cell = k * grid * grid / passes;
    offsets.push_back({(cell % grid + within(rng)) / grid - 0.5, (cell / grid + within(rng)) / grid - 0.5});
  }
  return offsets;
}

// The cloud splatted in every pass.
class Splats final : public FrameSource {
 public:
  Splats(const Drawing& drawing, const RenderOptions& options) : drawing_(drawing), options_(options) {}
  runtime::Box framed(Framing framing) const override { return framed_box(drawing_, framing); }
  Pass fill(const Camera& camera, FrameBuffer& frame) override {
    splat(drawing_, camera, options_.splat_scale, frame);
    return {drawing_, options_.contours};
  }

 private:
  const Drawing& drawing_;
  const RenderOptions& options_;
};

Camera fitted_camera(const runtime::Box& framed, const RenderOptions& options) {
  const ViewOptions& view = options.view;
  const int margin = options.legend ? legend_margin(view.width, view.height, *options.legend) : 0;
  return Camera(framed, view, margin);
}

}  // namespace

Camera camera_of(const Drawing& drawing, const RenderOptions& options) {
  return fitted_camera(framed_box(drawing, options.view.framing), options);
}

Camera camera_of(const FrameSource& source, const RenderOptions& options) {
  return fitted_camera(source.framed(options.view.framing), options);
}

Image render(const Drawing& drawing, const RenderOptions& options) {
  if (drawing.points.size() >= (std::size_t{1} << 32)) throw std::invalid_argument("too many points to render (at most 2^32 - 1)");
  Splats splats(drawing, options);
  return render(splats, options);
}

Image render(FrameSource& source, const RenderOptions& options) {
  if (options.antialias < 1 || options.antialias > max_antialias)
    throw std::invalid_argument("antialiasing must be from 1 to " + std::to_string(max_antialias) + " passes");
  if (options.contours.size() > 255) throw std::invalid_argument("too many contour fields (at most 255)");
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  return arena.execute([&] {
    const Camera camera = camera_of(source, options);
    Image image = empty_image(camera.width(), camera.height());
    image.background = options.shading.background;
    FrameBuffer frame;
    Shading shading = options.shading;
    for (const ContourLines& lines : options.contours) shading.contours.push_back(lines.color);
    const std::vector<std::array<double, 2>> offsets = jitter_offsets(options.antialias);
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      const Camera pass = camera.jittered(offsets[k][0], offsets[k][1]);
      const Pass drawn = source.fill(pass, frame);
      mark_contours(drawn.drawing, pass, drawn.contours, frame);
      add_shaded(frame, drawn.drawing, shading, pass, image);
      if (k == 0) {
        for (std::size_t i = 0; i < frame.size(); ++i) image.depth[i] = frame.depth(i);
      }
    }
    if (options.antialias > 1) {
      const float scale = 1.0F / static_cast<float>(options.antialias);
      for (float& v : image.rgba) v *= scale;
    }
    if (options.legend) draw_legend(image, *options.legend);
    draw_contour_key(image, options.contours);
    return image;
  });
}

}  // namespace isocloud::render
