// The entry point of the module isocloud_jit: codegen's LLVM half behind
// the table of jit_module.h.
#include <string>
#include <vector>

#include "jit_engine.h"
#include "jit_module.h"
#include "object_writer.h"

namespace isocloud::codegen {

namespace {

JitCode load(const KernelSources& sources, const KernelSet& set) {
  auto& engine = llvm_backend::JitEngine::instance();
  const std::string prefix = engine.unique_prefix();
  std::vector<std::string> symbols;
  for (Kernel k : set.kernels()) symbols.push_back(kernel_symbol(prefix, k));
  JitCode loaded;
  loaded.code = engine.load(llvm_backend::object_files(sources, set, prefix, ""), symbols, loaded.addresses);
  return loaded;
}

const JitModule table{&load, &llvm_backend::object_files, &llvm_backend::module_bytes};

}  // namespace

}  // namespace isocloud::codegen

extern "C" __attribute__((visibility("default"))) const isocloud::codegen::JitModule* isocloud_jit_module();

const isocloud::codegen::JitModule* isocloud_jit_module() { return &isocloud::codegen::table; }
