// From what is drawn to a picture, in three parts: a frame buffer per pass
// (splatting the cloud, or ray casting), shaded into the image, jittered
// passes averaged for antialiasing, then the overlays (the legend) drawn on top.
#pragma once

#include <optional>
#include <span>

#include "isocloud/render/camera.h"
#include "isocloud/render/contours.h"
#include "isocloud/render/drawing.h"
#include "isocloud/render/frame_buffer.h"
#include "isocloud/render/image.h"
#include "isocloud/render/legend.h"
#include "isocloud/render/shading.h"

namespace isocloud::render {

// The limits of a picture, the same for every front end.
inline constexpr int max_antialias = 64;  // jittered passes
inline constexpr int min_image_side = 16, max_image_side = 16384;

// The most memory rendering a width x height picture takes: the frame
// buffer's planes, the image and the sum of antialiased passes.
std::size_t picture_memory_bytes(int width, int height);

// Throws std::runtime_error, saying what it needs and what there is, where
// that is more than three quarters of this machine's memory: such a picture
// would fail far into its work, or make the machine swap.
void check_picture_memory(int width, int height);

struct RenderOptions {
  ViewOptions view;
  int antialias = 1;  // jittered passes averaged
  Shading shading;
  double splat_scale = 1;  // splat side over the projected node diagonal
  std::optional<Legend> legend;  // drawn over the image, unaffected by antialiasing
  int threads = 0;               // 0: all cores
  // Drawn in every pass, listed in a key at the lower left. Not owned (object
  // space holds a model per point): the caller keeps them through render().
  std::span<const ContourLines> contours;
};

// What one pass drew: the points its frame's sources index, and the contour
// lines to mark on it (their nodes, in object space, one per point).
struct Pass {
  const Drawing& drawing;
  std::span<const ContourLines> contours;
};

// What fills each pass's frame buffer.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The box the camera frames.
  virtual runtime::Box framed(Framing framing) const = 0;
  // Fills `frame` as `camera` sees it (resized to its image). What it
  // returns stays valid until the next call.
  virtual Pass fill(const Camera& camera, FrameBuffer& frame) = 0;
};

// The camera `render` uses for `drawing`: fitted to framed_box(drawing,
// view.framing), left of the legend's margin where there is a legend.
// Throws what Camera's constructor throws.
Camera camera_of(const Drawing& drawing, const RenderOptions& options);
// The same for the box a source frames.
Camera camera_of(const FrameSource& source, const RenderOptions& options);

// Throws std::invalid_argument for antialiasing outside [1, max_antialias],
// more than 2^32 - 1 points, more than 255 contours, contours
// mark_contours refuses, or a view the camera refuses.
Image render(const Drawing& drawing, const RenderOptions& options);
// The passes filled by `source`; options.splat_scale is the source's
// business, options.contours are listed in the key and give the lines'
// colours, and each pass marks the lines it returns. Throws what the other
// overload throws for the options, and what the source throws.
Image render(FrameSource& source, const RenderOptions& options);

}  // namespace isocloud::render
