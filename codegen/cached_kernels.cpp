#include "cached_kernels.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "cache_writer.h"
#include "isocloud/codegen/kernel_cache.h"
#include "system.h"
#include "temporaries.h"

namespace isocloud::codegen {

namespace {

namespace fs = std::filesystem;

constexpr const char* symbol_prefix = "isocloud_cached";

std::uint64_t hash64(const std::string& text, std::uint64_t seed) {
  std::uint64_t h = seed ^ (text.size() * 0x9e3779b97f4a7c15ULL);
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  h ^= h >> 33, h *= 0xff51afd7ed558ccdULL, h ^= h >> 33, h *= 0xc4ceb9fe1a85ec53ULL, h ^= h >> 33;
  return h;
}

fs::path entry_file(const fs::path& folder, const std::string& tag) {
  char name[40];
  std::snprintf(name, sizeof name, "%016llx%016llx.so", static_cast<unsigned long long>(hash64(tag, 0xcbf29ce484222325ULL)),
                static_cast<unsigned long long>(hash64(tag, 0x84222325cbf29ce4ULL)));
  return folder / name;
}

// An entry holds its tag and then what load_cached reports beside the code.
std::string held_text(const std::string& tag, bool mean_value_is_natural) {
  return tag + "\nmean-value " + (mean_value_is_natural ? "natural" : "form");
}

// The kernels of `set` in the loaded library `handle`, if it was built for `tag`.
std::optional<CachedKernels> kernels_in(void* handle, const std::string& tag, const KernelSet& set) {
  const std::string tag_symbol = std::string(symbol_prefix) + "_tag";
  const auto* held = static_cast<const char*>(dlsym(handle, tag_symbol.c_str()));
  CachedKernels kernels{{std::shared_ptr<const void>(handle, [](const void* h) { dlclose(const_cast<void*>(h)); }), {}},
                        false};
  if (held == nullptr) return std::nullopt;
  if (held == held_text(tag, true)) kernels.mean_value_is_natural = true;
  else if (held != held_text(tag, false)) return std::nullopt;
  for (Kernel k : set.kernels()) {
    void* address = dlsym(handle, kernel_symbol(symbol_prefix, k).c_str());
    if (address == nullptr) return std::nullopt;
    kernels.code.addresses.push_back(address);
  }
  return kernels;
}

std::optional<CachedKernels> open_entry(const fs::path& file, const std::string& tag, const KernelSet& set) {
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) return std::nullopt;
  return kernels_in(handle, tag, set);
}

// Least recently used first (a hit renews an entry's time), until the
// folder holds at most three quarters of the bound. Entries another
// process removes first are skipped; a process using one keeps its mapping.
void evict(const fs::path& folder, std::uintmax_t max_bytes) {
  struct Entry {
    fs::path file;
    std::uintmax_t bytes;
    fs::file_time_type used;
  };
  std::vector<Entry> entries;
  std::uintmax_t total = 0;
  std::error_code error;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, error)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(".") || !name.ends_with(".so") || !e.is_regular_file(error)) continue;
    entries.push_back({e.path(), e.file_size(error), e.last_write_time(error)});
    total += entries.back().bytes;
  }
  if (total <= max_bytes) return;
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.used < b.used; });
  for (const Entry& e : entries) {
    if (total <= max_bytes / 4 * 3) break;
    if (fs::remove(e.file, error)) total -= e.bytes;
  }
}

}  // namespace

std::optional<CachedKernels> load_cached(const std::string& tag, const KernelSet& set) {
  const KernelCacheSettings settings = kernel_cache_settings();
  const fs::path file = entry_file(settings.folder, tag);
  auto code = open_entry(file, tag, set);
  if (code) utimensat(AT_FDCWD, file.c_str(), nullptr, 0);
  return code;
}

std::optional<CachedKernels> compile_cached(const std::string& tag, const KernelSources& sources,
                                           const KernelSet& set) {
  const KernelCacheSettings settings = kernel_cache_settings();
  std::error_code error;
  fs::create_directories(settings.folder.parent_path(), error);
  mkdir(settings.folder.c_str(), 0700);  // private, as the XDG base directory rules ask
  // Linked beside its final name and renamed there: another process sees
  // the whole library or none. Made first: an unwritable folder costs no
  // compile that the caller would repeat. Until the entry is written, a
  // fatal signal removes it and the linker's objects (temporaries.h).
  auto guard = std::make_shared<SignalGuard>();
  std::shared_ptr<TemporaryFile> staging;
  try {
    staging = std::make_shared<TemporaryFile>(settings.folder, ".staging", ".so");
    staging->close();
  } catch (const std::runtime_error&) {
    return std::nullopt;
  }
  auto objects = std::make_shared<const std::vector<std::string>>(
      jit_module().object_files(sources, set, symbol_prefix, held_text(tag, !sources.use_mean_value)));
  CachedKernels compiled{jit_module().load_objects(*objects, set, symbol_prefix), !sources.use_mean_value};
  // The entry is linked while this process goes on with the code above: the
  // linker took a tenth of Boy's cold compile. Where it cannot link (no
  // linker), the entry is not made, as before.
  write_entry_later([guard, staging, objects, file = entry_file(settings.folder, tag), settings] {
    link_objects(*objects, staging->path());
    if (std::rename(staging->path().c_str(), file.c_str()) != 0) return;
    staging->release();
    evict(settings.folder, settings.max_bytes);
  });
  return compiled;
}

}  // namespace isocloud::codegen
