// What render asks of OpenImageIO, which lives in the module
// isocloud_images (render/images/, opened by codegen/module_loader.h when
// an image other than PNG is written or text is drawn): OpenImageIO brings
// about 260 shared libraries, 0.4 s of start-up (issue 13).
#pragma once

#include <filesystem>
#include <string>

#include "isocloud/render/image.h"

namespace isocloud::render {

struct ImageModule {
  // Writes `image` to `path` in the format `extension` names (see
  // write_image). Throws std::runtime_error with the reason.
  void (*write)(const Image& image, const std::filesystem::path& path, const std::string& extension);
  // The width in pixels of `text` in DejaVu Sans at `font_size`; -1 when
  // the font cannot be found.
  int (*text_width)(const std::string& text, int font_size);
  // Draws `text` in `ink` with its baseline at y, starting at x (or ending
  // there, when `align_right`). False when the font cannot be found.
  bool (*draw_text)(Image& image, int x, int y, const std::string& text, int font_size, const float* ink,
                    bool align_right);
};

// The module's functions, opened on first use. Throws std::runtime_error
// when the module cannot be opened.
const ImageModule& image_module();

inline constexpr const char* image_module_entry = "isocloud_images_module";

}  // namespace isocloud::render
