#include "isocloud/render/color.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace isocloud::render {

namespace {

// A few of the CSS colour names, enough to name a surface's two sides.
constexpr std::array<std::pair<const char*, unsigned>, 16> named = {{
    {"white", 0xffffff}, {"black", 0x000000}, {"grey", 0x808080}, {"gray", 0x808080},
    {"red", 0xd03030}, {"green", 0x40a040}, {"blue", 0x3060d0}, {"gold", 0xffd700},
    {"orange", 0xff9020}, {"purple", 0x9040c0}, {"steelblue", 0x4682b4}, {"teal", 0x008080},
    {"salmon", 0xfa8072}, {"ivory", 0xfffff0}, {"crimson", 0xdc143c}, {"skyblue", 0x87ceeb},
}};

Rgb from_hex(unsigned v) {
  return {static_cast<float>((v >> 16) & 0xff) / 255.0F, static_cast<float>((v >> 8) & 0xff) / 255.0F,
          static_cast<float>(v & 0xff) / 255.0F};
}

Rgb mix(const Rgb& a, const Rgb& b, double t) {
  const auto f = static_cast<float>(t);
  return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f};
}

}  // namespace

Rgb parse_color(const std::string& text) {
  for (const auto& [name, value] : named) {
    if (text == name) return from_hex(value);
  }
  unsigned hex = 0;
  int used = 0;
  if (text.size() == 7 && text[0] == '#' && std::sscanf(text.c_str() + 1, "%6x%n", &hex, &used) == 1 && used == 6)
    return from_hex(hex);
  float r = 0, g = 0, b = 0;
  const auto unit = [](float c) { return c >= 0 && c <= 1; };  // false for NaN
  if (std::sscanf(text.c_str(), "%f,%f,%f%n", &r, &g, &b, &used) == 3 && static_cast<std::size_t>(used) == text.size() &&
      unit(r) && unit(g) && unit(b))
    return {r, g, b};
  std::string names;
  for (const auto& entry : named) names += std::string(names.empty() ? "" : ", ") + entry.first;
  throw std::invalid_argument("unknown colour '" + text + "': give a name (" + names +
                              "), #rrggbb, or r,g,b with each in [0, 1]");
}

Rgb diverging(double t) {
  if (std::isnan(t)) return {0.6F, 0.6F, 0.6F};
  t = std::clamp(t, -1.0, 1.0);
  const Rgb blue = from_hex(0x2a4fa8), white = {0.97F, 0.97F, 0.97F}, red = from_hex(0xb02025);
  return t < 0 ? mix(white, blue, -t) : mix(white, red, t);
}

}  // namespace isocloud::render
