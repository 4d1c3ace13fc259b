// A rendered image: linear RGBA floats, premultiplied (alpha is the
// fraction of samples that hit the surface), the background to composite
// them over, and the depth of the nearest point per pixel (infinity where none).
#pragma once

#include <filesystem>
#include <vector>

#include "isocloud/render/color.h"

namespace isocloud::render {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgba;   // row by row, top row first
  std::vector<float> depth;  // per pixel
  Rgb background{1, 1, 1};

  Image(int w, int h);
  float* pixel(int x, int y) { return &rgba[4 * (static_cast<std::size_t>(y) * width + x)]; }
  const float* pixel(int x, int y) const { return &rgba[4 * (static_cast<std::size_t>(y) * width + x)]; }
};

// What Image(width, height) makes, its planes on huge pages where the system
// allows it: a 4 KiB page fault costs some 20 us on a virtual machine, and
// the 7,000 of a 1200 x 1200 image took longer than the whole rendering.
Image empty_image(int width, int height);

// Writes the image in the format its extension names (EXR: float RGBA,
// premultiplied, and a Z channel; PNG and the others: 8-bit RGB over the
// background; a path without an extension, such as "-" for standard output,
// gets PNG). `path` is an output as codegen/output_file.h takes it. Throws std::runtime_error naming the path and the reason.
void write_image(const Image& image, const std::filesystem::path& path);

}  // namespace isocloud::render
