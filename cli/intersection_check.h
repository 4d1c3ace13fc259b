// What the commands say of --intersect surfaces whose curve came out empty.
#pragma once

#include <ostream>

#include "isocloud/scene/session.h"

namespace isocloud::cli {

// For each curve of `scene` without a point in `cloud` (computed in `box`):
// throws std::runtime_error naming its --intersect surface if that surface
// does not meet the box, and otherwise writes a warning to `warnings` (it
// meets the box but not the first surface). Whether it meets the box is a
// coarse engine run of the surface alone without pruning, stopped at its
// first point: the exclusion test is sound, so no point means no zero in
// the box. Keeps what `session` had kept; checks nothing in a partial cloud.
void check_intersections(scene::Session& session, const scene::Scene& scene, const scene::Run& run,
                         const scene::CloudResult& cloud, std::ostream& warnings);

}  // namespace isocloud::cli
