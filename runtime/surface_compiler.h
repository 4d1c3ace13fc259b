// SurfaceFunctions for an expression, from the chosen back end (the JIT by
// default), with the exclusion test chosen: the paper's interval test, its
// affine comparison, or the mean-value form.
#pragma once

#include <optional>
#include <string_view>

#include "isocloud/ir/graph.h"
#include "isocloud/runtime/surface_functions.h"

namespace isocloud::runtime {

enum class ExclusionTest { Interval, Affine, MeanValue };

// "interval", "affine", "mvf".
std::optional<ExclusionTest> parse_exclusion_test(std::string_view name);

// Compiles f (adding its derivatives to `graph`) with `backend`. Throws
// std::runtime_error where the back end fails.
SurfaceFunctions compile_surface(ir::Graph& graph, ir::NodeId f, ExclusionTest test,
                                 codegen::Backend backend = codegen::Backend::Jit);

}  // namespace isocloud::runtime
