#include "jit_engine.h"

#include <mutex>
#include <stdexcept>

#include <llvm/ExecutionEngine/Orc/LLJIT.h>
#include <llvm/Support/MemoryBuffer.h>

#include "target.h"

namespace isocloud::codegen::llvm_backend {

struct JitEngine::State {
  std::mutex mutex;
  std::unique_ptr<llvm::orc::LLJIT> jit;
  unsigned long long modules = 0;
};

class LoadedCode {
 public:
  LoadedCode(JitEngine::State& state, llvm::orc::JITDylib& dylib) : state_(state), dylib_(dylib) {}
  ~LoadedCode() {
    std::lock_guard lock(state_.mutex);
    llvm::consumeError(state_.jit->getExecutionSession().removeJITDylib(dylib_));
  }
  LoadedCode(const LoadedCode&) = delete;
  LoadedCode& operator=(const LoadedCode&) = delete;

 private:
  JitEngine::State& state_;
  llvm::orc::JITDylib& dylib_;
};

namespace {

template <class T>
T checked(llvm::Expected<T> value, const char* what) {
  if (!value) throw std::runtime_error(std::string(what) + ": " + llvm::toString(value.takeError()));
  return std::move(*value);
}

}  // namespace

JitEngine& JitEngine::instance() {
  static JitEngine* engine = new JitEngine();  // deliberately never destroyed
  return *engine;
}

JitEngine::JitEngine() : state_(std::make_unique<State>()) {
  host_target_machine(false);  // initialises LLVM's native target
  auto builder = checked(llvm::orc::JITTargetMachineBuilder::detectHost(), "LLVM cannot describe the host");
  builder.setCodeGenOptLevel(llvm::CodeGenOptLevel::Aggressive);
  // Library functions (exp, sin, ...) resolve to this process's C library:
  // every JITDylib that createJITDylib makes links LLJIT's one of the
  // process's symbols (LLJITBuilder's LinkProcessSymbolsByDefault).
  state_->jit = checked(llvm::orc::LLJITBuilder().setJITTargetMachineBuilder(std::move(builder)).create(),
                        "cannot start the LLVM JIT");
}

// Each load links into a JITDylib of its own, so that objects that define
// the same names (kernel cache entries: kernel_cache.h) load side by side.
std::shared_ptr<LoadedCode> JitEngine::load(const std::vector<std::string>& objects,
                                            const std::vector<std::string>& symbols, std::vector<void*>& addresses) {
  std::lock_guard lock(state_->mutex);
  auto created = state_->jit->createJITDylib("isocloud" + std::to_string(state_->modules++));
  if (!created) throw std::runtime_error("cannot add code to the JIT: " + llvm::toString(created.takeError()));
  llvm::orc::JITDylib& dylib = *created;
  addresses.clear();
  try {
    for (const std::string& object : objects) {
      if (auto error = state_->jit->addObjectFile(dylib, llvm::MemoryBuffer::getMemBufferCopy(object)))
        throw std::runtime_error("cannot add code to the JIT: " + llvm::toString(std::move(error)));
    }
    for (const std::string& symbol : symbols)
      addresses.push_back(checked(state_->jit->lookup(dylib, symbol), "cannot compile").toPtr<void*>());
  } catch (...) {
    llvm::consumeError(state_->jit->getExecutionSession().removeJITDylib(dylib));
    throw;
  }
  return std::make_shared<LoadedCode>(*state_, dylib);
}

}  // namespace isocloud::codegen::llvm_backend
