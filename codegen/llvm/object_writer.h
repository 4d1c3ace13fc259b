// The kernels as LLVM IR text or an object file, optimised for the host CPU,
// for `isocloud compile`.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "isocloud/codegen/kernels.h"

namespace isocloud::codegen::llvm_backend {

// Builds the kernels of `sources` in `set`, named from `name`, and returns
// LLVM IR (as_text) or a position-independent object file; a non-empty
// `tag` is defined as the C string <name>_tag (see jit_module.h). Built in
// memory: the caller writes the file (output_file.h), so that a failed write
// is reported as our error, never as LLVM's "IO failure on output stream"
// abort (issue 15, item 9). Throws std::runtime_error with the reason.
std::string module_bytes(const KernelSources& sources, const KernelSet& set, std::string_view name, bool as_text,
                         std::string_view tag);

// The kernels of `set` as position-independent object files, one per
// kernel group (kernel_builder.h), compiled at once on the machine's cores;
// names and tag as module_bytes (the tag in the first). Throws
// std::runtime_error with the reason.
std::vector<std::string> object_files(const KernelSources& sources, const KernelSet& set, std::string_view name,
                                      std::string_view tag);

}  // namespace isocloud::codegen::llvm_backend
