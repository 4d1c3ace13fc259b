// The machine code of one expression's kernels as raw function pointers, for
// hot loops: what the JIT and loaded emitted code both hand out.
#pragma once

#include <array>
#include <cstddef>

#include "isocloud/codegen/evaluator_ops.h"
#include "isocloud/codegen/kernels.h"

namespace isocloud::codegen {

using PointFn = double (*)(double x, double y, double z);
using BatchFn = void (*)(std::size_t n, const double* x, const double* y, const double* z, double* out);
using GradientFn = double (*)(double x, double y, double z, double grad[3]);
using GradientBatchFn = void (*)(std::size_t n, const double* x, const double* y, const double* z, double* value,
                                 double* gx, double* gy, double* gz);
using IntervalFn = isocloud_interval (*)(isocloud_interval x, isocloud_interval y, isocloud_interval z);
using IntervalBatchFn = void (*)(std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                                 const isocloud_interval* z, isocloud_interval* out);
using RayBatchFn = void (*)(std::size_t n, const double ray[6], const isocloud_interval* t, isocloud_interval* value,
                            isocloud_interval* slope);

// The function pointer type of each signature.
template <Signature> struct SignatureFunction;
template <> struct SignatureFunction<Signature::Point> { using type = PointFn; };
template <> struct SignatureFunction<Signature::PointBatch> { using type = BatchFn; };
template <> struct SignatureFunction<Signature::Gradient> { using type = GradientFn; };
template <> struct SignatureFunction<Signature::GradientBatch> { using type = GradientBatchFn; };
template <> struct SignatureFunction<Signature::Box> { using type = IntervalFn; };
template <> struct SignatureFunction<Signature::BoxBatch> { using type = IntervalBatchFn; };
template <> struct SignatureFunction<Signature::BoxPartsBatch> { using type = IntervalBatchFn; };
template <> struct SignatureFunction<Signature::RayBatch> { using type = RayBatchFn; };

template <Kernel K>
using KernelFunction = typename SignatureFunction<kernel_info(K).signature>::type;

// Every function is pure and may be called from any number of threads at
// once. Those not compiled are null. The interval kernels enclose f over the
// box (the range over the points where f is defined; NaN bounds where it is
// defined nowhere): sound, since rounding is outward. The mean-value kernels
// give the mean-value form F(c) + G(X).(X - c) intersected with the natural
// enclosure: as sound, and much tighter on small boxes. The ray kernel is
// described at KernelSet::ray.
struct Kernels {
  std::array<void*, kernel_count> address{};  // indexed by Kernel
  // The mean-value kernels give the natural enclosure (kernels.h,
  // KernelSources::use_mean_value): calling them adds nothing.
  bool mean_value_is_natural = false;

  template <Kernel K>
  KernelFunction<K> get() const {
    return reinterpret_cast<KernelFunction<K>>(address[kernel_index(K)]);
  }
  PointFn point() const { return get<Kernel::Point>(); }
  BatchFn batch() const { return get<Kernel::Batch>(); }
  GradientFn gradient() const { return get<Kernel::Gradient>(); }
  GradientBatchFn gradient_batch() const { return get<Kernel::GradientBatch>(); }
  IntervalFn interval() const { return get<Kernel::Interval>(); }
  IntervalBatchFn interval_batch() const { return get<Kernel::IntervalBatch>(); }
  IntervalFn mean_value() const { return get<Kernel::MeanValue>(); }
  IntervalBatchFn mean_value_batch() const { return get<Kernel::MeanValueBatch>(); }
  IntervalBatchFn mean_value_parts() const { return get<Kernel::MeanValueParts>(); }
  RayBatchFn ray_batch() const { return get<Kernel::RayBatch>(); }
};

}  // namespace isocloud::codegen
