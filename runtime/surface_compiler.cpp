#include "isocloud/runtime/surface_compiler.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <vector>

#include "isocloud/codegen/affine.h"
#include "isocloud/ir/tape.h"

namespace isocloud::runtime {

std::optional<ExclusionTest> parse_exclusion_test(std::string_view name) {
  if (name == "interval") return ExclusionTest::Interval;
  if (name == "affine") return ExclusionTest::Affine;
  if (name == "mvf") return ExclusionTest::MeanValue;
  return std::nullopt;
}

namespace {

// The natural enclosure first where it pays, since it is several times
// cheaper; the mean-value form for the boxes it cannot exclude, gathered
// into one batch. The form is intersected with the natural enclosure, so a
// box the natural one excludes, the form excludes too: the verdicts are the
// same either way. The form comes from the parts kernel (kernels.h,
// KernelSet::mean_value_parts), so that the boxes it cannot exclude leave
// their FormStart for their children. Where the natural enclosure excludes
// few boxes, the form alone may cost less (Cyclide, Steiner), or not (Boy,
// whose form is 4 times the natural enclosure's work): each thread keeps the
// time per box of both ways (timing one call in four) and takes the cheaper,
// but for one call in 16, which takes each way in turn so that both times
// stay current.
class MeanValueAfterNatural {
 public:
  explicit MeanValueAfterNatural(std::shared_ptr<const codegen::Evaluator> e) : evaluator_(std::move(e)) {}

  bool operator()(std::size_t n, const isocloud_interval* bx, const isocloud_interval* by, const isocloud_interval* bz,
                  isocloud_interval* result, FormStart* starts) {
    const std::size_t call = calls_++;
    const bool explore = call % 16 == 0;
    const bool natural_first = explore ? (call / 16) % 2 == 0 : seconds_per_box_[0] <= seconds_per_box_[1];
    // One call in four is timed: reading the clock twice a call was 1% of
    // the engine on this kind of machine.
    if (!explore && call % 4 != 0) {
      run(natural_first, n, bx, by, bz, result, starts);
      return true;
    }
    const auto start = std::chrono::steady_clock::now();
    run(natural_first, n, bx, by, bz, result, starts);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    double& average = seconds_per_box_[natural_first ? 0 : 1];
    average = 0.9 * average + 0.1 * seconds / static_cast<double>(std::max<std::size_t>(n, 1));
    return true;
  }

 private:
  void run(bool natural_first, std::size_t n, const isocloud_interval* bx, const isocloud_interval* by,
           const isocloud_interval* bz, isocloud_interval* result, FormStart* starts) {
    if (natural_first) {
      natural_then_form(n, bx, by, bz, result, starts);
    } else {
      form(n, bx, by, bz, result, starts, nullptr);
    }
  }

  // The form over n boxes into result[at[k]] (result[k] where at is null),
  // and the starts of those it cannot exclude into starts[at[k]].
  void form(std::size_t n, const isocloud_interval* bx, const isocloud_interval* by, const isocloud_interval* bz,
            isocloud_interval* result, FormStart* starts, const std::size_t* at) {
    parts_.resize(5 * n);
    evaluator_->mean_value_parts(n, bx, by, bz, parts_.data());
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = at != nullptr ? at[k] : k;
      result[i] = parts_[k];
      if (starts != nullptr && may_hold_surface(result[i]))
        starts[i] = {parts_[n + k], {parts_[2 * n + k], parts_[3 * n + k], parts_[4 * n + k]}};
    }
  }

  void natural_then_form(std::size_t n, const isocloud_interval* bx, const isocloud_interval* by,
                         const isocloud_interval* bz, isocloud_interval* result, FormStart* starts) {
    evaluator_->interval_batch(n, bx, by, bz, result);
    x_.clear();
    y_.clear();
    z_.clear();
    index_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (!(result[i].lo <= 0 && result[i].hi >= 0)) continue;
      x_.push_back(bx[i]);
      y_.push_back(by[i]);
      z_.push_back(bz[i]);
      index_.push_back(i);
    }
    form(index_.size(), x_.data(), y_.data(), z_.data(), result, starts, index_.data());
  }

  std::shared_ptr<const codegen::Evaluator> evaluator_;
  std::vector<isocloud_interval> x_, y_, z_, parts_;
  std::vector<std::size_t> index_;
  std::size_t calls_ = 0;
  std::array<double, 2> seconds_per_box_{0, 0};  // decaying averages: natural first, the form alone
};

// Whether f has an operation with a pole: where its argument jumps through
// infinity, f may change sign without a zero.
bool has_poles(const ir::Graph& graph, ir::NodeId f) {
  const ir::Tape tape(graph, std::vector<ir::NodeId>{f});
  for (const ir::Instruction& in : tape.instructions()) {
    if (in.op == ir::Op::Div || in.op == ir::Op::Tan || in.op == ir::Op::Pow || (in.op == ir::Op::PowInt && in.n < 0))
      return true;
  }
  return false;
}

}  // namespace

SurfaceFunctions compile_surface(ir::Graph& graph, ir::NodeId f, ExclusionTest test, codegen::Backend backend) {
  // Where the mean-value kernels would give the natural enclosure, they are not built.
  if (test == ExclusionTest::MeanValue && !codegen::mean_value_form_applies(graph, f)) test = ExclusionTest::Interval;
  const codegen::KernelSet set{.gradient = true, .interval = test != ExclusionTest::Affine, .mean_value = false,
                               .vectorized_intervals = true, .mean_value_parts = test == ExclusionTest::MeanValue};
  std::shared_ptr<const codegen::Evaluator> e = codegen::make_evaluator(graph, f, set, backend);
  SurfaceFunctions s{[e](std::size_t n, const double* x, const double* y, const double* z, double* out) {
                       e->batch(n, x, y, z, out);
                     },
                     [e](std::size_t n, const double* x, const double* y, const double* z, double* value, double* gx,
                         double* gy, double* gz) { e->gradient_batch(n, x, y, z, value, gx, gy, gz); },
                     {}, e, has_poles(graph, f)};
  switch (test) {
    case ExclusionTest::Interval:
      s.make_enclosure = [e] {
        return BoxEnclosure([e](std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                                const isocloud_interval* z, isocloud_interval* out, FormStart*) {
          e->interval_batch(n, x, y, z, out);
          return false;
        });
      };
      break;
    case ExclusionTest::MeanValue:
      s.make_enclosure = [e] { return BoxEnclosure(MeanValueAfterNatural(e)); };
      break;
    case ExclusionTest::Affine: {
      auto tape = std::make_shared<const ir::Tape>(graph, std::vector<ir::NodeId>{f});
      s.make_enclosure = [tape] {
        auto affine = std::make_shared<codegen::AffineEvaluator>(*tape);
        return BoxEnclosure([affine](std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                                     const isocloud_interval* z, isocloud_interval* out, FormStart*) {
          for (std::size_t i = 0; i < n; ++i) out[i] = (*affine)(x[i], y[i], z[i]);
          return false;
        });
      };
      break;
    }
  }
  return s;
}

}  // namespace isocloud::runtime
