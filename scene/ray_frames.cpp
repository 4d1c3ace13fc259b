#include "ray_frames.h"

#include <cmath>

#include "isocloud/scene/contour_nodes.h"
#include "isocloud/scene/point_fields.h"
#include "isocloud/scene/session.h"

namespace isocloud::scene {

RayFrames::RayFrames(render::RayCasting casting, const runtime::Box& framed, HitFields fields, int passes)
    : casting_(std::move(casting)), framed_(framed), fields_(std::move(fields)), passes_(passes),
      progress_(std::move(casting_.progress)) {
  // Each pass reports its share of the whole image.
  if (progress_) casting_.progress = [this](double f) { progress_((pass_ + f) / passes_); };
}

runtime::Box RayFrames::framed(render::Framing framing) const {
  return framing == render::Framing::Points ? framed_ : fields_.box;
}

render::Pass RayFrames::fill(const render::Camera& camera, render::FrameBuffer& frame) {
  const render::RayStats pass = render::cast_rays(casting_, camera, frame, hits_);
  ++pass_;
  if (pass.cancelled) throw Cancelled();
  stats_ += pass;

  drawing_.reset();
  render::Drawing& d = drawing_.emplace(render::drawing_of(hits_, fields_.box));
  if (fields_.clip || fields_.clip_box) d.marks = clip_marks(fields_.clip.get(), fields_.clip_box, hits_, fields_.band, fields_.threads);
  if (fields_.color) {
    d.field = evaluate_at_points(*fields_.color, hits_, fields_.threads);
    for (std::size_t i = 0; i < hits_.size(); ++i) {
      if (hits_[i].object != 0) d.field[i] = std::nanf("");
    }
    d.field_range = fields_.field_range;
  }
  lines_ = fields_.contours;
  for (render::ContourLines& lines : lines_) {
    if (lines.space == render::ContourSpace::Object)
      lines.nodes = node_fields(hits_, {fields_.box, fields_.surface, lines.field, fields_.threads});
  }
  return {d, lines_};
}

}  // namespace isocloud::scene
