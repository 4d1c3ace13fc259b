#include "object_writer.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <stdexcept>
#include <thread>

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

std::string object_bytes(llvm::Module& module, llvm::TargetMachine& machine) {
  llvm::SmallVector<char, 0> bytes;
  llvm::raw_svector_ostream out(bytes);
  llvm::legacy::PassManager passes;
  if (machine.addPassesToEmitFile(passes, out, nullptr, llvm::CodeGenFileType::ObjectFile))
    throw std::runtime_error("LLVM cannot write object files for this host");
  passes.run(module);
  return {bytes.data(), bytes.size()};
}

// The box blocks' pipeline for the vectorised interval kernels alone: on
// point and gradient kernels it gave slower code than O3 (T_8's batch
// kernel a seventh slower), and they compile in a few milliseconds.
Pipeline pipeline_for(const KernelSet& set, const std::vector<KernelGroup>& groups) {
  const bool boxes = std::all_of(groups.begin(), groups.end(), [](KernelGroup g) {
    return g == KernelGroup::Interval || g == KernelGroup::MeanValue || g == KernelGroup::MeanValueParts ||
           g == KernelGroup::MeanValueCentres;
  });
  return set.vectorized_intervals && boxes ? Pipeline::BoxBlocks : Pipeline::Standard;
}

// The length of the program that an interval group's kernels evaluate on
// boxes; 0 for the other groups (point, gradient, ray: not measured).
std::size_t box_program_instructions(const KernelSources& s, KernelGroup group) {
  switch (group) {
    case KernelGroup::Values:
    case KernelGroup::Gradient:
    case KernelGroup::Ray: return 0;
    case KernelGroup::Interval:
    case KernelGroup::MeanValueCentres: return s.value.instructions().size();
    case KernelGroup::MeanValue:
    case KernelGroup::MeanValueParts: return s.with_gradient.instructions().size();
  }
  return 0;
}

// A module of interval groups alone, of programs this long or longer, gets
// LLVM's Less code generation, not Aggressive: Boy's engine set (interval
// programs of 70 and 163 instructions) then compiled in 0.198 s rather than
// 0.205 (medians of 12 interleaved runs), its kernels as fast to within the
// noise. Short programs compile in a tenth of a second either way, and Less
// made Mitre's parts kernel 13% slower; point and gradient kernels compile
// in milliseconds.
constexpr std::size_t min_less_codegen_instructions = 64;

llvm::CodeGenOptLevel codegen_level(const KernelSources& sources, const std::vector<KernelGroup>& groups) {
  const auto long_box_group = [&](KernelGroup g) {
    return box_program_instructions(sources, g) >= min_less_codegen_instructions;
  };
  return std::all_of(groups.begin(), groups.end(), long_box_group) ? llvm::CodeGenOptLevel::Less
                                                                   : llvm::CodeGenOptLevel::Aggressive;
}

// The kernels of `groups`, optimised, as an object file or IR text; in a
// context and with a target machine of its own, so that groups can be
// compiled on threads at once.
std::string compile_groups(const KernelSources& sources, const KernelSet& set, std::string_view name,
                           const std::vector<KernelGroup>& groups, std::string_view tag, bool as_text) {
  auto machine = host_target_machine(true, codegen_level(sources, groups));
  llvm::LLVMContext context;
  llvm::Module module(std::string(name), context);
  prepare_module(module, *machine);
  build_kernels(module, sources, name, set, groups);
  if (!tag.empty()) define_tag(module, name, tag);
  optimize(module, *machine, pipeline_for(set, groups));
  if (!as_text) return object_bytes(module, *machine);
  std::string text;
  llvm::raw_string_ostream out(text);
  module.print(out, nullptr);
  return text;
}

}  // namespace

std::string module_bytes(const KernelSources& sources, const KernelSet& set, std::string_view name, bool as_text,
                         std::string_view tag) {
  return compile_groups(sources, set, name, kernel_groups(sources, set), tag, as_text);
}

std::vector<std::string> object_files(const KernelSources& sources, const KernelSet& set, std::string_view name,
                                      std::string_view tag) {
  const std::vector<KernelGroup> groups = kernel_groups(sources, set);
  std::vector<std::string> objects(groups.size());
  std::vector<std::exception_ptr> errors(groups.size());
  std::atomic<std::size_t> taken{0};
  // The last groups (the interval kernels) cost the most: they go first.
  const auto work = [&] {
    for (std::size_t k; (k = taken++) < groups.size();) {
      const std::size_t g = groups.size() - 1 - k;
      try {
        objects[g] = compile_groups(sources, set, name, {groups[g]}, g == 0 ? tag : "", false);
      } catch (...) {
        errors[g] = std::current_exception();
      }
    }
  };
  const std::size_t threads = std::min<std::size_t>(groups.size(), std::max(1U, std::thread::hardware_concurrency()));
  std::vector<std::thread> helpers;
  for (std::size_t t = 1; t < threads; ++t) helpers.emplace_back(work);
  work();
  for (std::thread& t : helpers) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return objects;
}

}  // namespace isocloud::codegen::llvm_backend
