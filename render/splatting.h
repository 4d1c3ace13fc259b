// Point splatting, the paper's way of drawing the cloud (Section III): each
// shown point covers a square, and each pixel keeps the nearest point.
#pragma once

#include "isocloud/render/camera.h"
#include "isocloud/render/drawing.h"
#include "isocloud/render/frame_buffer.h"

namespace isocloud::render {

// Fills `frame` (resized to the camera's image) with the nearest shown point
// at each pixel. A point's splat is a square whose side is its own node's
// projected diagonal times `splat_scale`, at least one pixel and at most the
// image; points behind the eye are not drawn. Curve points are drawn a node
// diagonal nearer than they are (at most half their depth nearer), so that a
// curve shows over the surfaces it lies on; the frame's depth is that nearer
// depth. The result does not depend on
// the order the threads splat in. Runs on the calling task arena's threads;
// at most 2^32 - 1 points.
void splat(const Drawing& drawing, const Camera& camera, double splat_scale, FrameBuffer& frame);

}  // namespace isocloud::render
