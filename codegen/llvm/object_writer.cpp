#include "object_writer.h"

#include <stdexcept>

#include <llvm/IR/LegacyPassManager.h>
#include <llvm/Support/FileSystem.h>
#include <llvm/Support/raw_ostream.h>

#include "kernel_builder.h"
#include "target.h"

namespace isocloud::codegen::llvm_backend {

void write_module(const KernelSources& sources, std::string_view name, bool as_text, const std::filesystem::path& path) {
  auto machine = host_target_machine(true);
  llvm::LLVMContext context;
  llvm::Module module(std::string(name), context);
  prepare_module(module, *machine);
  build_kernels(module, sources, name, every_kernel);
  optimize(module, *machine);
  std::error_code error;
  llvm::raw_fd_ostream out(path.string(), error, llvm::sys::fs::OF_None);
  if (error) throw std::runtime_error(error.message());
  if (as_text) {
    module.print(out, nullptr);
  } else {
    llvm::legacy::PassManager passes;
    if (machine->addPassesToEmitFile(passes, out, nullptr, llvm::CodeGenFileType::ObjectFile))
      throw std::runtime_error("LLVM cannot write object files for this host");
    passes.run(module);
  }
  out.close();
  if (out.has_error()) throw std::runtime_error(out.error().message());
}

}  // namespace isocloud::codegen::llvm_backend
