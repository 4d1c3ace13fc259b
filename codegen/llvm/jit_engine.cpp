#include "jit_engine.h"

#include <mutex>
#include <stdexcept>

#include <llvm/ExecutionEngine/Orc/ExecutionUtils.h>
#include <llvm/ExecutionEngine/Orc/LLJIT.h>

#include "target.h"

namespace isocloud::codegen::llvm_backend {

struct JitEngine::State {
  std::mutex mutex;
  std::unique_ptr<llvm::TargetMachine> machine;  // for the IR pipeline; the JIT has its own for code generation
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
  state_->machine = host_target_machine(false);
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

std::pair<std::unique_ptr<llvm::LLVMContext>, std::unique_ptr<llvm::Module>> JitEngine::new_module(
    const std::string& name) {
  auto context = std::make_unique<llvm::LLVMContext>();
  auto module = std::make_unique<llvm::Module>(name, *context);
  prepare_module(*module, *state_->machine);
  return {std::move(context), std::move(module)};
}

std::string JitEngine::unique_prefix() {
  std::lock_guard lock(state_->mutex);
  return "isocloud_jit" + std::to_string(state_->modules++);
}

std::shared_ptr<LoadedCode> JitEngine::load(std::unique_ptr<llvm::LLVMContext> context,
                                            std::unique_ptr<llvm::Module> module,
                                            const std::vector<std::string>& symbols, std::vector<void*>& addresses) {
  std::lock_guard lock(state_->mutex);
  optimize(*module, *state_->machine);
  auto tracker = state_->jit->getMainJITDylib().createResourceTracker();
  if (auto error = state_->jit->addIRModule(tracker, llvm::orc::ThreadSafeModule(std::move(module), std::move(context))))
    throw std::runtime_error("cannot add code to the JIT: " + llvm::toString(std::move(error)));
  addresses.clear();
  try {
    for (const std::string& symbol : symbols)
      addresses.push_back(checked(state_->jit->lookup(symbol), "cannot compile").toPtr<void*>());
  } catch (...) {
    llvm::consumeError(tracker->remove());
    throw;
  }
  return std::make_shared<LoadedCode>(*state_, tracker);
}

}  // namespace isocloud::codegen::llvm_backend
