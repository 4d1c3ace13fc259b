#include "object_writer.h"

#include <stdexcept>

#include <llvm/ADT/SmallVector.h>
#include <llvm/IR/Constants.h>
#include <llvm/IR/GlobalVariable.h>
#include <llvm/IR/LegacyPassManager.h>
#include <llvm/Support/raw_ostream.h>

#include "kernel_builder.h"
#include "target.h"

namespace isocloud::codegen::llvm_backend {

namespace {

void define_tag(llvm::Module& module, std::string_view name, std::string_view tag) {
  llvm::Constant* text = llvm::ConstantDataArray::getString(module.getContext(), llvm::StringRef(tag.data(), tag.size()));
  new llvm::GlobalVariable(module, text->getType(), true, llvm::GlobalValue::ExternalLinkage, text,
                           std::string(name) + "_tag");
}

}  // namespace

std::string module_bytes(const KernelSources& sources, const KernelSet& set, std::string_view name, bool as_text,
                         std::string_view tag) {
  auto machine = host_target_machine(true);
  llvm::LLVMContext context;
  llvm::Module module(std::string(name), context);
  prepare_module(module, *machine);
  build_kernels(module, sources, name, set);
  if (!tag.empty()) define_tag(module, name, tag);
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
