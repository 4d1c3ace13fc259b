// The legend bar of a colour map, drawn into the image's right margin.
#pragma once

#include <string>

#include "isocloud/render/image.h"

namespace isocloud::render {

struct Legend {
  double range;       // the map runs from -range (bottom) to +range (top)
  std::string title;  // what is coloured, above the bar
};

// The width of the image's right margin the legend covers (bar, labels and
// a small gap): the picture is framed to the left of it. 0 where the image
// is too small for a legend; at most half the width.
int legend_margin(int width, int height, const Legend& legend);

// A vertical bar of the diverging map, labelled with the range and the
// title. Labels need a font (DejaVu Sans); without one only the bar is
// drawn. An image too small for a bar is left as it is.
void draw_legend(Image& image, const Legend& legend);

}  // namespace isocloud::render
