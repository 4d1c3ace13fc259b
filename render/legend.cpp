#include "isocloud/render/legend.h"

#include <algorithm>
#include <cstdio>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "isocloud/render/color.h"

namespace isocloud::render {

namespace {

std::string label(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%+.3g", v);
  return text;
}

}  // namespace

void draw_legend(Image& image, const Legend& legend) {
  const int unit = std::max(1, std::min(image.width, image.height) / 60);
  const int x0 = image.width - 7 * unit, x1 = image.width - 5 * unit;
  const int y0 = image.height / 5, y1 = image.height - image.height / 5;
  if (x0 < 0 || y1 <= y0) return;  // too small an image for a legend
  for (int y = y0; y < y1; ++y) {
    const Rgb c = diverging(1 - 2 * static_cast<double>(y - y0) / (y1 - y0 - 1));
    for (int x = x0; x < x1; ++x) {
      float* px = image.pixel(x, y);
      px[0] = c.r, px[1] = c.g, px[2] = c.b, px[3] = 1;
    }
  }
  OIIO::ImageBuf buffer(OIIO::ImageSpec(image.width, image.height, 4, OIIO::TypeDesc::FLOAT), image.rgba.data());
  const float ink[4] = {0.1F, 0.1F, 0.1F, 1};
  const int size = std::max(8, 2 * unit);
  const auto text = [&](int y, const std::string& s) {
    OIIO::ImageBufAlgo::render_text(buffer, x1 + unit / 2 - 5 * unit, y, s, size, "DejaVuSans", ink, OIIO::ImageBufAlgo::TextAlignX::Right);
  };
  text(y0 - size, legend.title);
  text(y0 + size / 2, label(legend.range));
  text((y0 + y1) / 2 + size / 3, "0");
  text(y1, label(-legend.range));
}

}  // namespace isocloud::render
