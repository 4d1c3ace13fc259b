#include "isocloud/render/legend.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "image_module.h"
#include "isocloud/render/color.h"

namespace isocloud::render {

namespace {

std::string label(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%+.3g", v);
  return text;
}

// Where the bar and its labels go in a width x height image.
struct Layout {
  int unit, x0, x1, y0, y1, font_size, text_right;
  struct Text {
    int y;
    std::string s;
  };
  std::vector<Text> texts;

  Layout(int width, int height, const Legend& legend)
      : unit(std::max(1, std::min(width, height) / 60)), x0(width - 7 * unit), x1(width - 5 * unit), y0(height / 5),
        y1(height - height / 5), font_size(std::max(8, 2 * unit)), text_right(x1 + unit / 2 - 5 * unit),
        texts{{y0 - font_size, legend.title}, {y0 + font_size / 2, label(legend.range)}, {(y0 + y1) / 2 + font_size / 3, "0"},
              {y1, label(-legend.range)}} {}
  bool fits() const { return x0 >= 0 && y1 > y0; }
};

// "label: c1, c2, ..." with each level to three significant digits, as
// many levels as fit in `room` pixels (then "...").
std::string key_text(const ContourLines& lines, int font_size, int room) {
  const auto fits = [&](const std::string& t) {
    return image_module().text_width(t, font_size) <= room;
  };
  std::string text = lines.label + ":";
  for (std::size_t k = 0; k < lines.levels.size(); ++k) {
    char level[32];
    std::snprintf(level, sizeof level, "%s %.3g", k == 0 ? "" : ",", lines.levels[k]);
    if (!fits(text + level + ", ...")) return text + (k == 0 ? " ..." : ", ...");
    text += level;
  }
  return text;
}

}  // namespace

int legend_margin(int width, int height, const Legend& legend) {
  const Layout layout(width, height, legend);
  if (!layout.fits()) return 0;
  int left = layout.x0;
  for (const Layout::Text& t : layout.texts) {
    if (const int text = image_module().text_width(t.s, layout.font_size); text >= 0)
      left = std::min(left, layout.text_right - text);
  }
  return std::clamp(width - left + layout.unit, 0, width / 2);
}

void draw_legend(Image& image, const Legend& legend) {
  const Layout layout(image.width, image.height, legend);
  if (!layout.fits()) return;
  for (int y = layout.y0; y < layout.y1; ++y) {
    const Rgb c = diverging(1 - 2 * static_cast<double>(y - layout.y0) / (layout.y1 - layout.y0 - 1));
    for (int x = layout.x0; x < layout.x1; ++x) {
      float* px = image.pixel(x, y);
      px[0] = c.r, px[1] = c.g, px[2] = c.b, px[3] = 1;
    }
  }
  const float ink[4] = {0.1F, 0.1F, 0.1F, 1};
  for (const Layout::Text& t : layout.texts)
    image_module().draw_text(image, layout.text_right, t.y, t.s, layout.font_size, ink, true);
}

// Veils the rows from `top` down in the background colour, so that a key
// drawn there reads over whatever the picture has under it.
void veil(Image& image, int top, int right) {
  constexpr float opacity = 0.8F;
  const Rgb& bg = image.background;
  const float c[4] = {static_cast<float>(bg.r), static_cast<float>(bg.g), static_cast<float>(bg.b), 1};
  for (int y = std::max(0, top); y < image.height; ++y) {
    for (int x = 0; x < std::min(right, image.width); ++x) {
      float* px = image.pixel(x, y);
      for (int k = 0; k < 4; ++k) px[k] = (1 - opacity) * px[k] + opacity * c[k];
    }
  }
}

void draw_contour_key(Image& image, std::span<const ContourLines> contours) {
  if (contours.empty()) return;
  const int unit = std::max(1, std::min(image.width, image.height) / 60), font_size = std::max(8, 3 * unit / 2);
  const int stroke = 3 * unit, x = unit + stroke + unit / 2;
  const float ink[4] = {0.1F, 0.1F, 0.1F, 1};
  int y = image.height - unit - static_cast<int>(contours.size() - 1) * font_size * 3 / 2;
  std::vector<std::string> texts;
  int right = 0;
  for (const ContourLines& lines : contours) {
    texts.push_back(key_text(lines, font_size, image.width - x - unit));
    right = std::max(right, x + std::max(0, image_module().text_width(texts.back(), font_size)) + unit);
  }
  veil(image, y - font_size - unit / 2, right);
  for (std::size_t k = 0; k < contours.size(); ++k) {
    const ContourLines& lines = contours[k];
    if (!image_module().draw_text(image, x, y, texts[k], font_size, ink, false)) return;
    const int thick = std::max(1, static_cast<int>(std::lround(lines.width)));
    for (int sy = y - font_size / 3 - thick / 2; sy < y - font_size / 3 - thick / 2 + thick; ++sy) {
      for (int sx = unit; sx < unit + stroke && sy >= 0 && sx < image.width; ++sx) {
        float* px = image.pixel(sx, sy);
        px[0] = lines.color.r, px[1] = lines.color.g, px[2] = lines.color.b, px[3] = 1;
      }
    }
    y += font_size * 3 / 2;
  }
}

}  // namespace isocloud::render
