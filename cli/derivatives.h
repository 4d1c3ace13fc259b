// What `diff --wrt` and the REPL's `diff` compute: a derivative, the
// gradient, the Hessian or a curvature, as labelled components.
#pragma once

#include <string>
#include <vector>

#include "isocloud/ir/derivative.h"

namespace isocloud::cli {

struct DerivativeComponent {
  ir::NodeId node;
  std::string label;  // empty for a single result
};

// wrt: x, y, z, grad, hessian, gauss or mean; throws std::runtime_error otherwise.
std::vector<DerivativeComponent> derivative_components(ir::Differentiator& d, ir::NodeId f, const std::string& wrt);

}  // namespace isocloud::cli
