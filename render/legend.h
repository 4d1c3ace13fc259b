// The legend bar of a colour map, drawn into the image's right margin.
#pragma once

#include <string>

#include "isocloud/render/image.h"

namespace isocloud::render {

// A vertical bar of the diverging map from -range (bottom) to +range (top),
// labelled with the range and `title`. Labels need a font (DejaVu Sans);
// without one only the bar is drawn.
void draw_legend(Image& image, double range, const std::string& title);

}  // namespace isocloud::render
