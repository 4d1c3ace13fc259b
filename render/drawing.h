// What is drawn: the points of a cloud, what is shown of each, the values
// they are coloured by, and the box that frames them.
#pragma once

#include <cstdint>
#include <vector>

#include "isocloud/render/camera.h"
#include "isocloud/runtime/engine.h"

namespace isocloud::render {

// What is drawn of each point.
enum class Mark : std::uint8_t { Hidden, Shown, Cut };

struct Drawing {
  const runtime::PointList& points;
  double box_side;          // the engine box's largest side: a point's node side is box_side * 2^-depth
  runtime::Box box;         // the engine box (Framing::Box frames it)
  std::vector<Mark> marks;  // per point; empty: all shown
  std::vector<float> field;  // per point, coloured by the diverging map; empty: front and back colours
  double field_range = 1;    // the field value drawn fully saturated

  bool shown(std::size_t i) const { return marks.empty() || marks[i] != Mark::Hidden; }
  // The side of the plotting node that point i stands for.
  double node_side(std::size_t i) const;
};

// The drawing of a cloud as the engine made it in `box`: every point shown,
// no field.
Drawing drawing_of(const runtime::PointCloud& cloud, const runtime::Box& box);
// The same for points that stand for a cloud made in `box` (moved copies of
// its points included).
Drawing drawing_of(const runtime::PointList& points, const runtime::Box& box);

// The box the camera frames: for Framing::Points the bounding box of the
// shown points' nodes (each point grown by half its node's side, so that a
// lone point still has a size), or the engine box where no finite point is
// shown; for Framing::Box the engine box. Uses the calling task arena's threads.
runtime::Box framed_box(const Drawing& drawing, Framing framing);

}  // namespace isocloud::render
