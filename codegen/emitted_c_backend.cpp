// The emitted-C back end: c_source() compiled by the system C compiler into
// a shared library in a private temporary folder, and loaded with dlopen.
#include <dlfcn.h>
#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "backends.h"
#include "c_source.h"
#include "isocloud/codegen/output_file.h"
#include "system.h"

namespace isocloud::codegen {

namespace fs = std::filesystem;

namespace {

// A fresh folder only this process can enter, removed with what is in it.
class PrivateFolder {
 public:
  PrivateFolder() {
    std::string pattern = (fs::temp_directory_path() / "isocloud-cc-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("cannot make a temporary folder for the C compiler");
    path_ = pattern;
  }
  ~PrivateFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  PrivateFolder(const PrivateFolder&) = delete;
  PrivateFolder& operator=(const PrivateFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// No contraction into fused multiply-adds and no fast-math, so that the
// library computes what the JIT computes (docs/backends.md).
std::shared_ptr<void> compile_and_load(const std::string& source) {
  const PrivateFolder folder;
  const fs::path c = folder.path() / "f.c", library = folder.path() / "f.so";
  write_output(c, source);
  run_program({"cc", "-std=c99", "-O2", "-fPIC", "-shared", "-ffp-contract=off", "-o", library.string(), c.string(),
               "-lm"},
              "compile emitted C");
  void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) throw std::runtime_error(std::string("cannot load the compiled emitted C: ") + dlerror());
  return {handle, [](void* h) { dlclose(h); }};  // the mapping outlives the removed file
}

}  // namespace

std::shared_ptr<const Evaluator> make_emitted_c_evaluator(ir::Graph& graph, ir::NodeId f, const KernelSet& set) {
  const KernelSources sources = kernel_sources(graph, f, set);
  const std::string name = "f";
  std::shared_ptr<void> handle = compile_and_load(c_source(sources, name, "an expression", set));
  Kernels kernels;
  for (Kernel k : set.kernels()) {
    const std::string symbol = kernel_symbol(name, k);
    kernels.address[kernel_index(k)] = dlsym(handle.get(), symbol.c_str());
    if (kernels.address[kernel_index(k)] == nullptr) throw std::runtime_error("emitted C lacks " + symbol);
  }
  kernels.mean_value_is_natural = !sources.use_mean_value;
  return make_native_evaluator(Backend::EmittedC, kernels, std::move(handle));
}

}  // namespace isocloud::codegen
