// Interval evaluation of a tape by interpretation: the same evaluator_ops.h
// function per instruction, in the same order, as the JIT and emitted C, so
// it gives their enclosures (docs/backends.md).
#pragma once

#include <span>

#include "isocloud/codegen/evaluator_ops.h"
#include "isocloud/codegen/kernels.h"
#include "isocloud/ir/tape.h"

namespace isocloud::codegen {

// What the evaluator_ops function that interval_function(in.op) names gives
// for operands a (and b): one instruction, enclosed. Not for variables.
isocloud_interval interval_operation(const ir::Instruction& in, isocloud_interval a, isocloud_interval b);

// The enclosure of every root of `tape` over the box, into `out` (one per
// root). `slots` is scratch of at least tape.instructions().size(); with
// scratch of its own, any number of threads may call it at once.
void interpret_intervals(const ir::Tape& tape, isocloud_interval x, isocloud_interval y, isocloud_interval z,
                         std::span<isocloud_interval> slots, std::span<isocloud_interval> out);

// The mean-value form over a box X with centre c, and what it is built
// from, F(c) and the G_k(X) (kernels.h, KernelSet::mean_value_parts).
struct MeanValueParts {
  isocloud_interval form, centre_value;
  isocloud_interval gradient[3];
};
MeanValueParts interpret_mean_value_parts(const KernelSources& sources, isocloud_interval x, isocloud_interval y,
                                          isocloud_interval z, std::span<isocloud_interval> slots);

// The mean-value form of sources.value over the box, as the mean-value
// kernels compute it (the natural enclosure where !sources.use_mean_value).
// `slots` as above, for sources.with_gradient.
isocloud_interval interpret_mean_value(const KernelSources& sources, isocloud_interval x, isocloud_interval y,
                                       isocloud_interval z, std::span<isocloud_interval> slots);

// What the ray kernel gives for the segment t of the ray {ox, oy, oz, dx, dy,
// dz} (kernels.h, KernelSet::ray). `slots` as above, for sources.with_gradient.
struct RaySegment {
  isocloud_interval value, slope;
};
RaySegment interpret_ray_segment(const KernelSources& sources, const double ray[6], isocloud_interval t,
                                 std::span<isocloud_interval> slots);

}  // namespace isocloud::codegen
