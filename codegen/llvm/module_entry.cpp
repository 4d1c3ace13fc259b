// The entry point of the module isocloud_jit: codegen's LLVM half behind
// the table of jit_module.h.
#include <string>
#include <vector>

#include "jit_engine.h"
#include "jit_module.h"
#include "object_writer.h"

namespace isocloud::codegen {

namespace {

JitCode load_objects(const std::vector<std::string>& objects, const KernelSet& set, std::string_view name) {
  std::vector<std::string> symbols;
  for (Kernel k : set.kernels()) symbols.push_back(kernel_symbol(name, k));
  JitCode loaded;
  loaded.code = llvm_backend::JitEngine::instance().load(objects, symbols, loaded.addresses);
  return loaded;
}

// Each load has a JITDylib of its own (JitEngine::load), so one prefix serves all.
JitCode load(const KernelSources& sources, const KernelSet& set) {
  constexpr std::string_view prefix = "isocloud_jit";
  return load_objects(llvm_backend::object_files(sources, set, prefix, ""), set, prefix);
}

const JitModule table{&load, &load_objects, &llvm_backend::object_files, &llvm_backend::module_bytes};

}  // namespace

}  // namespace isocloud::codegen

extern "C" __attribute__((visibility("default"))) const isocloud::codegen::JitModule* isocloud_jit_module();

const isocloud::codegen::JitModule* isocloud_jit_module() { return &isocloud::codegen::table; }
