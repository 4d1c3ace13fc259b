// The kernel cache's entries (kernel_cache.h): shared libraries named by a
// hash of their tag, each holding the tag it was built for.
#pragma once

#include <optional>
#include <string>

#include "isocloud/codegen/kernels.h"
#include "jit_module.h"

namespace isocloud::codegen {

// What identifies an expression's kernels across processes: isocloud's
// version and build, LLVM's version, the CPU, the kernel set and the
// printed formula `formula`.
std::string cache_tag(const std::string& formula, const KernelSet& set);

// An entry's kernels, and whether its mean-value kernels give the natural
// enclosure (Kernels::mean_value_is_natural).
struct CachedKernels {
  JitCode code;
  bool mean_value_is_natural;
};

// The entry for `tag`, loaded; nothing when there is none (or it holds
// another tag, or cannot be loaded).
std::optional<CachedKernels> load_cached(const std::string& tag, const KernelSet& set);

// Compiles the kernels of `set` through the JIT module and loads them into
// this process's JIT, and links them into the entry for `tag` on the
// cache's writing thread (cache_writer.h; without a linker, no entry is
// made); nothing when the cache folder cannot be written, so that the
// caller compiles in memory instead. Errors of compilation itself are thrown.
std::optional<CachedKernels> compile_cached(const std::string& tag, const KernelSources& sources, const KernelSet& set);

// Count a compile, and its seconds, for compile_stats().
void count_compile(bool from_cache);
void add_compile_seconds(double seconds);

}  // namespace isocloud::codegen
