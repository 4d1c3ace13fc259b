// The persistent kernel cache: the JIT's kernels kept as shared libraries
// in $XDG_CACHE_HOME/isocloud (default ~/.cache/isocloud), so that a later
// process loads an expression's kernels instead of compiling them again
// (issue 13). docs/architecture.md, "Kernel cache", says how it is keyed,
// shared between processes and bounded.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace isocloud::codegen {

struct KernelCacheSettings {
  bool enabled;                    // false: every process compiles afresh
  std::string why_disabled;        // when not enabled: "--no-cache", "ISOCLOUD_NO_CACHE is set", ...
  std::filesystem::path folder;    // where the entries are
  std::uintmax_t max_bytes;        // past this, the least recently used entries go
};

// Where the cache is and whether it is used, from the environment:
// ISOCLOUD_NO_CACHE set to anything but "" or "0" turns it off;
// ISOCLOUD_CACHE_MAX_MB bounds it (default 256; fractions allowed).
KernelCacheSettings kernel_cache_settings();

// Turns the cache off (or on again) for this process: `--no-cache`.
void set_kernel_cache_enabled(bool enabled);

// Waits until the entries of the kernels this process compiled are in the
// cache. A compile returns before its entry is linked, which is done on a
// thread of its own and finished at exit; a process that leaves by _exit
// calls this first, or its entries are lost.
void finish_kernel_cache_writes();

// What compiling has cost this process so far, over all back ends: the
// seconds spent in make_evaluator (evaluator.h) and how many JIT kernel
// sets came from the cache or were compiled.
struct CompileStats {
  double seconds = 0;
  int cache_hits = 0;
  int compiled = 0;
};
CompileStats compile_stats();

}  // namespace isocloud::codegen
