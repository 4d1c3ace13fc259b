// The legend bar of a colour map, drawn into the image's right margin.
#pragma once

#include <string>

#include "isocloud/render/image.h"

namespace isocloud::render {

struct Legend {
  double range;       // the map runs from -range (bottom) to +range (top)
  std::string title;  // what is coloured, above the bar
};

// A vertical bar of the diverging map, labelled with the range and the
// title. Labels need a font (DejaVu Sans); without one only the bar is
// drawn. An image too small for a bar is left as it is.
void draw_legend(Image& image, const Legend& legend);

}  // namespace isocloud::render
