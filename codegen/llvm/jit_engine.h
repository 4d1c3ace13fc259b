// The process's one LLJIT: adds optimised modules and hands out the
// addresses of their functions. All of LLVM's JIT state stays behind this.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>

namespace isocloud::codegen::llvm_backend {

// Keeps a module's code alive; the code is freed when the last copy goes.
class LoadedCode;

class JitEngine {
 public:
  // Created on first use and never destroyed (compiled code may be used until exit).
  static JitEngine& instance();

  // A fresh module for the JIT's target, to build kernels into.
  std::pair<std::unique_ptr<llvm::LLVMContext>, std::unique_ptr<llvm::Module>> new_module(const std::string& name);

  // Optimises and adds the module, then resolves `symbols` into `addresses`.
  // Thread-safe. Throws std::runtime_error when LLVM fails.
  std::shared_ptr<LoadedCode> load(std::unique_ptr<llvm::LLVMContext> context, std::unique_ptr<llvm::Module> module,
                                   const std::vector<std::string>& symbols, std::vector<void*>& addresses);

  // A name no other module of this process uses.
  std::string unique_prefix();

  struct State;

 private:
  JitEngine();
  std::unique_ptr<State> state_;
};

}  // namespace isocloud::codegen::llvm_backend
