#include "isocloud/render/image.h"

#include <unistd.h>

#include <algorithm>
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

// The channels that the format keeps: RGB, then A where it has alpha, then
// Z where it keeps float channels (EXR).
std::vector<float> interleave(const Image& image, int channels) {
  std::vector<float> out;
  out.reserve(image.depth.size() * static_cast<std::size_t>(channels));
  for (std::size_t i = 0; i < image.depth.size(); ++i) {
    for (int c = 0; c < std::min(channels, 4); ++c) out.push_back(image.rgba[4 * i + static_cast<std::size_t>(c)]);
    if (channels == 5) out.push_back(image.depth[i]);
  }
  return out;
}

void write_with_oiio(const Image& image, const fs::path& path, const std::string& shown_name) {
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) throw std::runtime_error("cannot write '" + shown_name + "': no image format for its extension (try .png or .exr)");
  const bool floats = path.extension() == ".exr";
  const int channels = floats ? 5 : out->supports("alpha") != 0 ? 4 : 3;
  OIIO::ImageSpec spec(image.width, image.height, channels, floats ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  const std::vector<std::string> names = {"R", "G", "B", "A", "Z"};
  spec.channelnames.assign(names.begin(), names.begin() + channels);
  spec.alpha_channel = channels >= 4 ? 3 : -1;
  spec.z_channel = floats ? 4 : -1;
  spec.attribute("Software", "isocloud");
  const std::vector<float> pixels = interleave(image, channels);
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
