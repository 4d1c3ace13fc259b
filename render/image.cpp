#include "isocloud/render/image.h"

#include <unistd.h>

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <OpenImageIO/imageio.h>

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

void write_with_oiio(const Image& image, const fs::path& path, const std::string& shown_name) {
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) throw std::runtime_error("cannot write '" + shown_name + "': no image format for its extension (try .png or .exr)");
  const bool exr = path.extension() == ".exr";
  OIIO::ImageSpec spec(image.width, image.height, exr ? 5 : 3, exr ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  if (exr) {
    spec.channelnames = {"R", "G", "B", "A", "Z"};
    spec.alpha_channel = 3;
    spec.z_channel = 4;
  }
  spec.attribute("Software", "isocloud");
  const std::vector<float> pixels = channels_for(image, exr);
  if (!out->open(path.string(), spec) || !out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) || !out->close())
    throw std::runtime_error("cannot write '" + shown_name + "': " + out->geterror());
}

}  // namespace

void write_image(const Image& image, const fs::path& path) {
  const fs::path directory = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(directory)) throw std::runtime_error("cannot write '" + path.string() + "': no such folder");
  // The temporary keeps the extension, which tells the library the format.
  const fs::path temporary = directory / ("." + path.stem().string() + ".isocloud-" + std::to_string(getpid()) + path.extension().string());
  try {
    write_with_oiio(image, temporary, path.string());
    fs::rename(temporary, path);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
}

}  // namespace isocloud::render
