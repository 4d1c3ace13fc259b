// Numerical derivatives: the independent oracle for symbolic differentiation.
#pragma once

#include <array>
#include <functional>
#include <optional>

namespace isocloud::testing {

using ScalarField = std::function<double(double, double, double)>;

// The derivative of f along axis `axis` at p by the fourth-order central
// difference with step h; empty where halving h changes the estimate by more
// than `agreement` (relative), i.e. near a kink or singularity where no
// difference quotient can be trusted.
std::optional<double> central_difference(const ScalarField& f, std::array<double, 3> p, int axis, double h,
                                         double agreement = 1e-7);

}  // namespace isocloud::testing
