#include "isocloud/render/image.h"

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <OpenImageIO/imageio.h>

#include "isocloud/codegen/output_file.h"

namespace isocloud::render {

namespace fs = std::filesystem;

Image::Image(int w, int h)
    : width(w), height(h), rgba(4 * static_cast<std::size_t>(w) * h, 0.0F),
      depth(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity()) {}

namespace {

// EXR keeps the premultiplied RGBA and the depth; the other formats get
// the colour over the background, opaque.
std::vector<float> channels_for(const Image& image, bool exr) {
  std::vector<float> out;
  out.reserve(image.depth.size() * (exr ? 5 : 3));
  const float background[3] = {image.background.r, image.background.g, image.background.b};
  for (std::size_t i = 0; i < image.depth.size(); ++i) {
    const float* px = &image.rgba[4 * i];
    if (exr) {
      out.insert(out.end(), px, px + 4);
      out.push_back(image.depth[i]);
    } else {
      for (int c = 0; c < 3; ++c) out.push_back(px[c] + (1 - px[3]) * background[c]);
    }
  }
  return out;
}

void write_with_oiio(const Image& image, const fs::path& path, const std::string& extension) {
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) throw std::runtime_error("no image format for its extension (try .png or .exr)");
  const bool exr = extension == ".exr";
  OIIO::ImageSpec spec(image.width, image.height, exr ? 5 : 3, exr ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  if (exr) {
    spec.channelnames = {"R", "G", "B", "A", "Z"};
    spec.alpha_channel = 3;
    spec.z_channel = 4;
  }
  spec.attribute("Software", "isocloud");
  const std::vector<float> pixels = channels_for(image, exr);
  if (!out->open(path.string(), spec) || !out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) || !out->close())
    throw std::runtime_error(out->geterror());
}

}  // namespace

void write_image(const Image& image, const fs::path& path) {
  // The library writes by name and reads the format from the extension: it
  // writes the output's staging file, which keeps the extension. No extension
  // ("-", /dev/stdout, a FIFO) is PNG.
  const std::string extension = path.has_extension() ? path.extension().string() : ".png";
  codegen::OutputFile out(path, extension);
  try {
    write_with_oiio(image, out.staging_path(), extension);
  } catch (const std::runtime_error& e) {
    out.fail(e.what());
  }
  out.commit();
}

}  // namespace isocloud::render
