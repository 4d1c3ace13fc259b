// What codegen asks of LLVM, which lives in the module isocloud_jit
// (codegen/llvm/, opened by module_loader.h on first use).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "isocloud/codegen/kernels.h"

namespace isocloud::codegen {

// Machine code in this process, alive while `code` is.
struct JitCode {
  std::shared_ptr<const void> code;
  std::vector<void*> addresses;  // one per kernel of the set, in KernelSet::kernels() order
};

struct JitModule {
  // Compiles the kernels of `set` into the process's JIT. Thread-safe.
  JitCode (*load)(const KernelSources& sources, const KernelSet& set);
  // Links object files that object_files made for `set` with `name` into the
  // process's JIT, each call's apart (so that the same names may load more
  // than once). Thread-safe.
  JitCode (*load_objects)(const std::vector<std::string>& objects, const KernelSet& set, std::string_view name);
  // The kernels of `set` as position-independent object files, one per
  // group of kernels that call only each other, compiled at once on the
  // machine's cores (what load links); the first defines the tag as
  // module_bytes does.
  std::vector<std::string> (*object_files)(const KernelSources& sources, const KernelSet& set, std::string_view name,
                                           std::string_view tag);
  // The kernels of `set`, named from `name`, optimised for the host, as LLVM
  // IR text or a position-independent object file. A non-empty `tag` is
  // also defined as the C string constant <name>_tag (the kernel cache's
  // check of what an object holds).
  std::string (*module_bytes)(const KernelSources& sources, const KernelSet& set, std::string_view name,
                              bool as_text, std::string_view tag);
};

// The module's functions; opened on the first call. Throws
// std::runtime_error when the module cannot be opened.
const JitModule& jit_module();

// The module's entry point, which returns its JitModule.
inline constexpr const char* jit_module_entry = "isocloud_jit_module";

}  // namespace isocloud::codegen
