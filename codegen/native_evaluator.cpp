#include "backends.h"

namespace isocloud::codegen {

namespace {

class NativeEvaluator final : public Evaluator {
 public:
  NativeEvaluator(Backend backend, const Kernels& kernels, std::shared_ptr<const void> code)
      : backend_(backend), kernels_(kernels), code_(std::move(code)) {}

  Backend backend() const override { return backend_; }
  double point(double x, double y, double z) const override { return at<Kernel::Point>()(x, y, z); }
  void batch(std::size_t n, const double* x, const double* y, const double* z, double* out) const override {
    at<Kernel::Batch>()(n, x, y, z, out);
  }
  double gradient(double x, double y, double z, double grad[3]) const override {
    return at<Kernel::Gradient>()(x, y, z, grad);
  }
  void gradient_batch(std::size_t n, const double* x, const double* y, const double* z, double* value, double* gx,
                      double* gy, double* gz) const override {
    at<Kernel::GradientBatch>()(n, x, y, z, value, gx, gy, gz);
  }
  isocloud_interval interval(isocloud_interval x, isocloud_interval y, isocloud_interval z) const override {
    return at<Kernel::Interval>()(x, y, z);
  }
  void interval_batch(std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                      const isocloud_interval* z, isocloud_interval* out) const override {
    at<Kernel::IntervalBatch>()(n, x, y, z, out);
  }
  isocloud_interval mean_value(isocloud_interval x, isocloud_interval y, isocloud_interval z) const override {
    return at<Kernel::MeanValue>()(x, y, z);
  }
  void mean_value_batch(std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                        const isocloud_interval* z, isocloud_interval* out) const override {
    at<Kernel::MeanValueBatch>()(n, x, y, z, out);
  }
  void mean_value_parts(std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                        const isocloud_interval* z, isocloud_interval* parts) const override {
    at<Kernel::MeanValueParts>()(n, x, y, z, parts);
  }
  void ray_batch(std::size_t n, const double ray[6], const isocloud_interval* t, isocloud_interval* value,
                 isocloud_interval* slope) const override {
    at<Kernel::RayBatch>()(n, ray, t, value, slope);
  }
  bool mean_value_is_natural() const override { return kernels_.mean_value_is_natural; }

 private:
  template <Kernel K>
  KernelFunction<K> at() const {
    const KernelFunction<K> f = kernels_.get<K>();
    if (f == nullptr) throw_kernel_not_built(K);
    return f;
  }

  Backend backend_;
  Kernels kernels_;
  std::shared_ptr<const void> code_;
};

}  // namespace

std::shared_ptr<const Evaluator> make_native_evaluator(Backend backend, const Kernels& kernels,
                                                       std::shared_ptr<const void> code) {
  return std::make_shared<const NativeEvaluator>(backend, kernels, std::move(code));
}

}  // namespace isocloud::codegen
