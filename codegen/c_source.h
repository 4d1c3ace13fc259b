// Emitted C: the kernels of kernels.h as one self-contained C99 file, and the
// header that declares them.
#pragma once

#include <string>
#include <string_view>

#include "isocloud/codegen/kernels.h"

namespace isocloud::codegen {

// C source defining the kernels of `name` in `kernels` (from sources made for
// at least those kernels); it includes evaluator_ops.h's text, so it needs
// only <math.h> and <stddef.h>. Compiled without floating-point contraction
// or fast-math, it computes what the JIT computes (docs/backends.md).
std::string c_source(const KernelSources& sources, std::string_view name, std::string_view formula,
                     const KernelSet& kernels = {});

// The header declaring every kernel of `name` (C and C++).
std::string c_header(std::string_view name, std::string_view formula);

// The text of evaluator_ops.h, as built into the library.
std::string_view evaluator_ops_source();

}  // namespace isocloud::codegen
