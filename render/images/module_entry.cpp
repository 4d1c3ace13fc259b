// The module isocloud_images: OpenImageIO's writers and text, behind the
// table of image_module.h.
#include <stdexcept>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include "image_module.h"

namespace isocloud::render {

namespace {

constexpr const char* font = "DejaVuSans";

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

void write(const Image& image, const std::filesystem::path& path, const std::string& extension) {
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

int text_width(const std::string& text, int font_size) {
  const OIIO::ROI size = OIIO::ImageBufAlgo::text_size(text, font_size, font);
  return size.defined() ? size.width() : -1;
}

bool draw_text(Image& image, int x, int y, const std::string& text, int font_size, const float* ink, bool align_right) {
  OIIO::ImageBuf buffer(OIIO::ImageSpec(image.width, image.height, 4, OIIO::TypeDesc::FLOAT), image.rgba.data());
  const auto align = align_right ? OIIO::ImageBufAlgo::TextAlignX::Right : OIIO::ImageBufAlgo::TextAlignX::Left;
  return OIIO::ImageBufAlgo::render_text(buffer, x, y, text, font_size, font, {ink, 4}, align);
}

const ImageModule table{&write, &text_width, &draw_text};

}  // namespace

}  // namespace isocloud::render

extern "C" __attribute__((visibility("default"))) const isocloud::render::ImageModule* isocloud_images_module();

const isocloud::render::ImageModule* isocloud_images_module() { return &isocloud::render::table; }
