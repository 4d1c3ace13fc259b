#include "object_writer.h"

#include <stdexcept>

#include <llvm/ADT/SmallVector.h>
#include <llvm/IR/LegacyPassManager.h>
#include <llvm/Support/raw_ostream.h>

#include "kernel_builder.h"
#include "target.h"

namespace isocloud::codegen::llvm_backend {

std::string module_bytes(const KernelSources& sources, std::string_view name, bool as_text) {
  auto machine = host_target_machine(true);
  llvm::LLVMContext context;
  llvm::Module module(std::string(name), context);
  prepare_module(module, *machine);
  build_kernels(module, sources, name, every_kernel);
  optimize(module, *machine);
  llvm::SmallVector<char, 0> bytes;
  llvm::raw_svector_ostream out(bytes);
  if (as_text) {
    module.print(out, nullptr);
  } else {
    llvm::legacy::PassManager passes;
    if (machine->addPassesToEmitFile(passes, out, nullptr, llvm::CodeGenFileType::ObjectFile))
      throw std::runtime_error("LLVM cannot write object files for this host");
    passes.run(module);
  }
  return {bytes.data(), bytes.size()};
}

}  // namespace isocloud::codegen::llvm_backend
