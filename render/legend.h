// The legend bar of a colour map, drawn into the image's right margin, and
// the key of the contour lines.
#pragma once

#include <span>
#include <string>

#include "isocloud/render/contours.h"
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

// The key of the contour lines at the image's lower left: per field a
// stroke of its colour and "label: c1, c2, ..." (the levels). Needs a font
// as draw_legend does; nothing is drawn without one or without contours.
// The rows it covers are veiled in the background colour so it reads over
// the picture.
void draw_contour_key(Image& image, std::span<const ContourLines> contours);

}  // namespace isocloud::render
