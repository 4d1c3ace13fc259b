#include "derivatives.h"

#include <stdexcept>

#include "isocloud/ir/curvature.h"

namespace isocloud::cli {

std::vector<DerivativeComponent> derivative_components(ir::Differentiator& d, ir::NodeId f, const std::string& wrt) {
  const char* axes = "xyz";
  if (wrt == "x" || wrt == "y" || wrt == "z") return {{d.derivative(f, static_cast<ir::Var>(wrt[0] - 'x')), ""}};
  if (wrt == "gauss") return {{ir::gaussian_curvature(d, f), ""}};
  if (wrt == "mean") return {{ir::mean_curvature(d, f), ""}};
  std::vector<DerivativeComponent> out;
  if (wrt == "grad") {
    const ir::Gradient g = d.gradient(f);
    for (int i = 0; i < 3; ++i) out.push_back({g[i], std::string("df/d") + axes[i]});
  } else if (wrt == "hessian") {
    const ir::Hessian h = d.hessian(f);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) out.push_back({h[i][j], std::string("d2f/d") + axes[i] + "d" + axes[j]});
    }
  } else {
    throw std::runtime_error("cannot differentiate with respect to '" + wrt + "' (x, y, z, grad, hessian, gauss or mean)");
  }
  return out;
}

}  // namespace isocloud::cli
