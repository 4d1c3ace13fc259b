// The interpreter back end: the reference the compiled back ends are tested
// against. It runs the very programs they translate (kernel_sources), so it
// computes what they compute, only slower.
#include <vector>

#include "backends.h"
#include "interval_interpreter.h"
#include "isocloud/codegen/scalar_program.h"

namespace isocloud::codegen {

namespace {

class InterpreterEvaluator final : public Evaluator {
 public:
  InterpreterEvaluator(KernelSources sources, const KernelSet& kernels)
      : s_(std::move(sources)), kernels_(kernels) {}

  Backend backend() const override { return Backend::Interpreter; }

  double point(double x, double y, double z) const override {
    require(Kernel::Point);
    double v = 0;
    std::vector<double> slots = scalar_slots(s_.value_program);
    interpret_scalar(s_.value_program, x, y, z, slots, std::span(&v, 1));
    return v;
  }
  void batch(std::size_t n, const double* x, const double* y, const double* z, double* out) const override {
    require(Kernel::Batch);
    std::vector<double> slots = scalar_slots(s_.value_program);
    for (std::size_t i = 0; i < n; ++i) interpret_scalar(s_.value_program, x[i], y[i], z[i], slots, std::span(out + i, 1));
  }
  double gradient(double x, double y, double z, double grad[3]) const override {
    require(Kernel::Gradient);
    double v[4];
    std::vector<double> slots = scalar_slots(s_.gradient_program);
    interpret_scalar(s_.gradient_program, x, y, z, slots, v);
    for (int k = 0; k < 3; ++k) grad[k] = v[k + 1];
    return v[0];
  }
  void gradient_batch(std::size_t n, const double* x, const double* y, const double* z, double* value, double* gx,
                      double* gy, double* gz) const override {
    require(Kernel::GradientBatch);
    std::vector<double> slots = scalar_slots(s_.gradient_program);
    for (std::size_t i = 0; i < n; ++i) {
      double v[4];
      interpret_scalar(s_.gradient_program, x[i], y[i], z[i], slots, v);
      value[i] = v[0];
      gx[i] = v[1];
      gy[i] = v[2];
      gz[i] = v[3];
    }
  }
  isocloud_interval interval(isocloud_interval x, isocloud_interval y, isocloud_interval z) const override {
    require(Kernel::Interval);
    std::vector<isocloud_interval> slots = interval_slots();
    return natural(x, y, z, slots);
  }
  void interval_batch(std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                      const isocloud_interval* z, isocloud_interval* out) const override {
    require(Kernel::IntervalBatch);
    std::vector<isocloud_interval> slots = interval_slots();
    for (std::size_t i = 0; i < n; ++i) out[i] = natural(x[i], y[i], z[i], slots);
  }
  isocloud_interval mean_value(isocloud_interval x, isocloud_interval y, isocloud_interval z) const override {
    require(Kernel::MeanValue);
    std::vector<isocloud_interval> slots = interval_slots();
    return interpret_mean_value(s_, x, y, z, slots);
  }
  void mean_value_batch(std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                        const isocloud_interval* z, isocloud_interval* out) const override {
    require(Kernel::MeanValueBatch);
    std::vector<isocloud_interval> slots = interval_slots();
    for (std::size_t i = 0; i < n; ++i) out[i] = interpret_mean_value(s_, x[i], y[i], z[i], slots);
  }
  void mean_value_parts(std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                        const isocloud_interval* z, isocloud_interval* parts) const override {
    require(Kernel::MeanValueParts);
    std::vector<isocloud_interval> slots = interval_slots();
    for (std::size_t i = 0; i < n; ++i) {
      const MeanValueParts p = interpret_mean_value_parts(s_, x[i], y[i], z[i], slots);
      parts[i] = p.form;
      parts[n + i] = p.centre_value;
      for (std::size_t k = 0; k < 3; ++k) parts[(2 + k) * n + i] = p.gradient[k];
    }
  }
  void ray_batch(std::size_t n, const double ray[6], const isocloud_interval* t, isocloud_interval* value,
                 isocloud_interval* slope) const override {
    require(Kernel::RayBatch);
    std::vector<isocloud_interval> slots = interval_slots();
    for (std::size_t i = 0; i < n; ++i) {
      const RaySegment r = interpret_ray_segment(s_, ray, t[i], slots);
      value[i] = r.value;
      slope[i] = r.slope;
    }
  }
  bool mean_value_is_natural() const override { return !s_.use_mean_value; }

 private:
  void require(Kernel kernel) const {
    if (!kernels_.contains(kernel)) throw_kernel_not_built(kernel);
  }
  // Scratch is made per call, so that calls from several threads share nothing.
  static std::vector<double> scalar_slots(const ScalarProgram& p) { return std::vector<double>(p.instructions.size()); }
  // with_gradient holds every instruction of value, and more.
  std::vector<isocloud_interval> interval_slots() const {
    return std::vector<isocloud_interval>(s_.with_gradient.instructions().size());
  }
  isocloud_interval natural(isocloud_interval x, isocloud_interval y, isocloud_interval z,
                            std::span<isocloud_interval> slots) const {
    isocloud_interval r;
    interpret_intervals(s_.value, x, y, z, slots, std::span(&r, 1));
    return r;
  }

  KernelSources s_;
  KernelSet kernels_;
};

}  // namespace

std::shared_ptr<const Evaluator> make_interpreter_evaluator(ir::Graph& graph, ir::NodeId f, const KernelSet& kernels) {
  return std::make_shared<const InterpreterEvaluator>(kernel_sources(graph, f, kernels), kernels);
}

}  // namespace isocloud::codegen
