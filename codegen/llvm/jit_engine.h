// The process's one LLJIT: links object files into the process and hands
// out the addresses of their functions. All of LLVM's JIT state stays
// behind this.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace isocloud::codegen::llvm_backend {

// Keeps a module's code alive; the code is freed when the last copy goes.
class LoadedCode;

class JitEngine {
 public:
  // Created on first use and never destroyed (compiled code may be used until exit).
  static JitEngine& instance();

  // Links the object files (object_writer.h), then resolves `symbols` into
  // `addresses`. Thread-safe. Throws std::runtime_error when LLVM fails.
  std::shared_ptr<LoadedCode> load(const std::vector<std::string>& objects, const std::vector<std::string>& symbols,
                                   std::vector<void*>& addresses);

  struct State;

 private:
  JitEngine();
  std::unique_ptr<State> state_;
};

}  // namespace isocloud::codegen::llvm_backend
