#include "target.h"

#include <mutex>
#include <stdexcept>

#include <llvm/ExecutionEngine/Orc/JITTargetMachineBuilder.h>
#include <llvm/IR/DiagnosticHandler.h>
#include <llvm/IR/DiagnosticInfo.h>
#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Verifier.h>
#include <llvm/Passes/PassBuilder.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/Support/raw_ostream.h>
#include <llvm/Transforms/IPO/AlwaysInliner.h>
#include <llvm/Transforms/IPO/GlobalDCE.h>
#include <llvm/Transforms/InstCombine/InstCombine.h>
#include <llvm/Transforms/Scalar/EarlyCSE.h>
#include <llvm/Transforms/Scalar/LoopPassManager.h>
#include <llvm/Transforms/Scalar/LoopUnrollPass.h>
#include <llvm/Transforms/Scalar/SROA.h>
#include <llvm/Transforms/Scalar/SimplifyCFG.h>
#include <llvm/Transforms/Vectorize/LoopVectorize.h>

namespace isocloud::codegen::llvm_backend {

std::unique_ptr<llvm::TargetMachine> host_target_machine(bool pic, llvm::CodeGenOptLevel level) {
  static std::once_flag initialised;
  std::call_once(initialised, [] {
    llvm::InitializeNativeTarget();
    llvm::InitializeNativeTargetAsmPrinter();
    llvm::InitializeNativeTargetAsmParser();
  });
  auto builder = llvm::orc::JITTargetMachineBuilder::detectHost();
  if (!builder) throw std::runtime_error("LLVM cannot describe the host: " + llvm::toString(builder.takeError()));
  builder->setCodeGenOptLevel(level);
  if (pic) builder->setRelocationModel(llvm::Reloc::PIC_);
  auto machine = builder->createTargetMachine();
  if (!machine) throw std::runtime_error("LLVM has no target machine for the host: " + llvm::toString(machine.takeError()));
  return std::move(*machine);
}

namespace {

// Takes the optimisers' remarks and warnings (a loop the vectorisation hint
// cannot vectorise, as one that calls atan2), which a JIT has no one to show;
// errors go on to LLVM's default handling.
struct QuietRemarks : llvm::DiagnosticHandler {
  bool handleDiagnostics(const llvm::DiagnosticInfo& info) override { return info.getSeverity() != llvm::DS_Error; }
};

// The passes that the box blocks of the vectorised interval kernels need
// (KernelBuilder::batch_loop), in about 0.6 of O3's time for code as fast or
// faster (docs/benchmarks.md): the evaluator ops inlined and simplified; the
// loops of constant count unrolled (T_n's recurrence, the copies into a
// block) and the block's loop vectorised; then the block's arrays, now read
// at constant offsets, promoted to registers, so that no wide load waits on
// the narrow stores that filled them (a store-forwarding stall that cost a
// quarter of a small kernel's speed).
llvm::ModulePassManager box_block_passes() {
  llvm::FunctionPassManager f;
  f.addPass(llvm::SROAPass(llvm::SROAOptions::ModifyCFG));
  f.addPass(llvm::EarlyCSEPass(true));
  f.addPass(llvm::InstCombinePass());
  f.addPass(llvm::SimplifyCFGPass());
  f.addPass(llvm::createFunctionToLoopPassAdaptor(llvm::LoopFullUnrollPass(3)));
  f.addPass(llvm::InstCombinePass());
  f.addPass(llvm::LoopVectorizePass());
  f.addPass(llvm::EarlyCSEPass(false));
  f.addPass(llvm::InstCombinePass());
  f.addPass(llvm::SimplifyCFGPass());
  f.addPass(llvm::SROAPass(llvm::SROAOptions::ModifyCFG));
  llvm::ModulePassManager m;
  m.addPass(llvm::AlwaysInlinerPass());
  m.addPass(llvm::createModuleToFunctionPassAdaptor(std::move(f)));
  m.addPass(llvm::GlobalDCEPass());
  return m;
}

}  // namespace

void prepare_module(llvm::Module& module, const llvm::TargetMachine& machine) {
  module.getContext().setDiagnosticHandler(std::make_unique<QuietRemarks>());
  module.setDataLayout(machine.createDataLayout());
  module.setTargetTriple(machine.getTargetTriple().str());
}

void optimize(llvm::Module& module, llvm::TargetMachine& machine, Pipeline pipeline) {
  std::string problems;
  llvm::raw_string_ostream out(problems);
  if (llvm::verifyModule(module, &out)) throw std::runtime_error("generated code does not verify: " + problems);
  llvm::LoopAnalysisManager loops;
  llvm::FunctionAnalysisManager functions;
  llvm::CGSCCAnalysisManager cgscc;
  llvm::ModuleAnalysisManager modules;
  llvm::PassBuilder builder(&machine);
  builder.registerModuleAnalyses(modules);
  builder.registerCGSCCAnalyses(cgscc);
  builder.registerFunctionAnalyses(functions);
  builder.registerLoopAnalyses(loops);
  builder.crossRegisterProxies(loops, functions, cgscc, modules);
  llvm::ModulePassManager passes = pipeline == Pipeline::BoxBlocks
                                       ? box_block_passes()
                                       : builder.buildPerModuleDefaultPipeline(llvm::OptimizationLevel::O3);
  passes.run(module, modules);
}

}  // namespace isocloud::codegen::llvm_backend
