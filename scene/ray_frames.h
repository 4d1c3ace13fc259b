// The passes of a ray-cast image (render/raycast.h): each pass's rays cast,
// and what is drawn of its hits worked out as it is for cloud points: the
// clipping's marks, the colour field, and object-space contour nodes.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "isocloud/codegen/evaluator.h"
#include "isocloud/render/raycast.h"
#include "isocloud/render/renderer.h"

namespace isocloud::scene {

// The fields of the hits, compiled once for every pass.
struct HitFields {
  runtime::Box box;  // the engine box: the lattice of the hits' nodes, and what Framing::Box frames
  std::shared_ptr<const codegen::Evaluator> clip;  // with its gradient; null: no clipping surface
  std::optional<runtime::Box> clip_box;
  double band = 0;  // hits this near the clipping surface are Cut
  std::shared_ptr<const codegen::Evaluator> color;  // null: no colour field
  double field_range = 1;
  // Levels chosen; in object space their nodes are made for each pass's hits.
  std::vector<render::ContourLines> contours;
  runtime::PointBatch surface;  // f, for the object-space nodes
  int threads = 0;
};

class RayFrames final : public render::FrameSource {
 public:
  // `framed`: the box the camera frames for Framing::Points (that of a
  // coarse cloud); `passes`: how many fill() calls the image takes, for progress.
  RayFrames(render::RayCasting casting, const runtime::Box& framed, HitFields fields, int passes);
  RayFrames(const RayFrames&) = delete;  // its progress callback points at it
  RayFrames& operator=(const RayFrames&) = delete;

  runtime::Box framed(render::Framing framing) const override;
  // Throws Cancelled when the casting's cancel flag stops it.
  render::Pass fill(const render::Camera& camera, render::FrameBuffer& frame) override;
  // Summed over the passes so far.
  const render::RayStats& stats() const { return stats_; }

 private:
  render::RayCasting casting_;
  runtime::Box framed_;
  HitFields fields_;
  int passes_, pass_ = 0;
  std::function<void(double)> progress_;
  render::RayStats stats_;
  runtime::PointList hits_;
  std::optional<render::Drawing> drawing_;
  std::vector<render::ContourLines> lines_;
};

}  // namespace isocloud::scene
