// The kernels as LLVM IR text or an object file, optimised for the host CPU,
// for `isocloud compile`.
#pragma once

#include <filesystem>
#include <string_view>

#include "isocloud/codegen/kernels.h"

namespace isocloud::codegen::llvm_backend {

// Builds every kernel (every_kernel) of `sources`, named from `name`, and writes LLVM IR
// (as_text) or a position-independent object file. Throws std::runtime_error
// with the reason (the caller names the file).
void write_module(const KernelSources& sources, std::string_view name, bool as_text, const std::filesystem::path& path);

}  // namespace isocloud::codegen::llvm_backend
