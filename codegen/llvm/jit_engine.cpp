#include "jit_engine.h"

#include <mutex>
#include <stdexcept>

#include <llvm/ExecutionEngine/Orc/ExecutionUtils.h>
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
  LoadedCode(JitEngine::State& state, llvm::orc::ResourceTrackerSP tracker) : state_(state), tracker_(std::move(tracker)) {}
  ~LoadedCode() {
    std::lock_guard lock(state_.mutex);
    llvm::consumeError(tracker_->remove());
  }
  LoadedCode(const LoadedCode&) = delete;
  LoadedCode& operator=(const LoadedCode&) = delete;

 private:
  JitEngine::State& state_;
  llvm::orc::ResourceTrackerSP tracker_;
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
  state_->jit = checked(llvm::orc::LLJITBuilder().setJITTargetMachineBuilder(std::move(builder)).create(),
                        "cannot start the LLVM JIT");
  // Library functions (exp, sin, ...) resolve to this process's C library.
  auto& dylib = state_->jit->getMainJITDylib();
  dylib.addGenerator(checked(llvm::orc::DynamicLibrarySearchGenerator::GetForCurrentProcess(
                                 state_->jit->getDataLayout().getGlobalPrefix()),
                             "cannot search the process for symbols"));
}

std::string JitEngine::unique_prefix() {
  std::lock_guard lock(state_->mutex);
  return "isocloud_jit" + std::to_string(state_->modules++);
}

std::shared_ptr<LoadedCode> JitEngine::load(const std::vector<std::string>& objects,
                                            const std::vector<std::string>& symbols, std::vector<void*>& addresses) {
  std::lock_guard lock(state_->mutex);
  auto tracker = state_->jit->getMainJITDylib().createResourceTracker();
  addresses.clear();
  try {
    for (const std::string& object : objects) {
      if (auto error = state_->jit->addObjectFile(tracker, llvm::MemoryBuffer::getMemBufferCopy(object)))
        throw std::runtime_error("cannot add code to the JIT: " + llvm::toString(std::move(error)));
    }
    for (const std::string& symbol : symbols)
      addresses.push_back(checked(state_->jit->lookup(symbol), "cannot compile").toPtr<void*>());
  } catch (...) {
    llvm::consumeError(tracker->remove());
    throw;
  }
  return std::make_shared<LoadedCode>(*state_, tracker);
}

}  // namespace isocloud::codegen::llvm_backend
