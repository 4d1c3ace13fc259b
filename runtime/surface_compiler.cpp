#include "isocloud/runtime/surface_compiler.h"

#include <memory>

#include "isocloud/codegen/affine.h"

namespace isocloud::runtime {

std::optional<ExclusionTest> parse_exclusion_test(std::string_view name) {
  if (name == "interval") return ExclusionTest::Interval;
  if (name == "affine") return ExclusionTest::Affine;
  if (name == "mvf") return ExclusionTest::MeanValue;
  return std::nullopt;
}

SurfaceFunctions compile_surface(ir::Graph& graph, ir::NodeId f, ExclusionTest test) {
  const codegen::KernelSet set{.gradient = true, .interval = test != ExclusionTest::Affine,
                               .mean_value = test == ExclusionTest::MeanValue};
  auto compiled = codegen::compile(graph, f, set);
  const codegen::Kernels& k = compiled->kernels();
  SurfaceFunctions s{k.point, k.batch, k.gradient, {}, compiled};
  switch (test) {
    case ExclusionTest::Interval:
      s.make_enclosure = [fn = k.interval_batch] { return BoxEnclosure(fn); };
      break;
    case ExclusionTest::MeanValue:
      // The natural enclosure first, since it is several times cheaper: the
      // mean-value form only for the boxes it cannot exclude.
      s.make_enclosure = [natural = k.interval_batch, form = k.mean_value] {
        return BoxEnclosure([natural, form](std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                                            const isocloud_interval* z, isocloud_interval* out) {
          natural(n, x, y, z, out);
          for (std::size_t i = 0; i < n; ++i) {
            if (out[i].lo <= 0 && out[i].hi >= 0) out[i] = form(x[i], y[i], z[i]);
          }
        });
      };
      break;
    case ExclusionTest::Affine: {
      auto tape = std::make_shared<const ir::Tape>(graph, std::vector<ir::NodeId>{f});
      s.make_enclosure = [tape] {
        auto affine = std::make_shared<codegen::AffineEvaluator>(*tape);
        return BoxEnclosure([affine](std::size_t n, const isocloud_interval* x, const isocloud_interval* y,
                                     const isocloud_interval* z, isocloud_interval* out) {
          for (std::size_t i = 0; i < n; ++i) out[i] = (*affine)(x[i], y[i], z[i]);
        });
      };
      break;
    }
  }
  return s;
}

}  // namespace isocloud::runtime
