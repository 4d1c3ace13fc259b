#include "isocloud/codegen/kernel_cache.h"

#include <sys/stat.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <mutex>

#include "cached_kernels.h"
#include "isocloud/codegen/module_loader.h"

namespace isocloud::codegen {

namespace {

namespace fs = std::filesystem;

std::atomic<bool> enabled_here{true};
std::mutex stats_mutex;
CompileStats stats;

bool set_in_environment(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' && std::string(value) != "0";
}

std::uintmax_t max_bytes_from_environment() {
  constexpr double default_mb = 256;
  const char* value = std::getenv("ISOCLOUD_CACHE_MAX_MB");
  char* end = nullptr;
  const double mb = value != nullptr ? std::strtod(value, &end) : 0;
  const bool given = value != nullptr && end != value && *end == '\0' && mb > 0 && mb < 1e9;
  return static_cast<std::uintmax_t>((given ? mb : default_mb) * 1024 * 1024);
}

fs::path cache_folder() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && fs::path(xdg).is_absolute())
    return fs::path(xdg) / "isocloud";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    return fs::path(home) / ".cache" / "isocloud";
  return {};
}

// Size and modification time of a file: a rebuilt program or module gets
// new entries, since its kernels may differ.
std::string file_identity(const fs::path& file) {
  struct stat s {};
  if (::stat(file.c_str(), &s) != 0) return "none";
  return std::to_string(s.st_size) + "@" + std::to_string(s.st_mtim.tv_sec) + "." + std::to_string(s.st_mtim.tv_nsec);
}

// The first processor's model and feature flags: the JIT compiles for them.
std::string cpu_description() {
  std::ifstream info("/proc/cpuinfo");
  std::string line, description;
  while (std::getline(info, line) && !line.empty())
    if (line.starts_with("model name") || line.starts_with("flags") || line.starts_with("Features") ||
        line.starts_with("CPU part"))
      description += line + "\n";
  return description;
}

}  // namespace

KernelCacheSettings kernel_cache_settings() {
  KernelCacheSettings settings{true, "", cache_folder(), max_bytes_from_environment()};
  if (!enabled_here) settings.why_disabled = "--no-cache";
  else if (set_in_environment("ISOCLOUD_NO_CACHE")) settings.why_disabled = "ISOCLOUD_NO_CACHE is set";
  else if (settings.folder.empty()) settings.why_disabled = "neither XDG_CACHE_HOME nor HOME is set";
  settings.enabled = settings.why_disabled.empty();
  return settings;
}

void set_kernel_cache_enabled(bool enabled) { enabled_here = enabled; }

CompileStats compile_stats() {
  std::lock_guard lock(stats_mutex);
  return stats;
}

void count_compile(bool from_cache) {
  std::lock_guard lock(stats_mutex);
  ++(from_cache ? stats.cache_hits : stats.compiled);
}

void add_compile_seconds(double seconds) {
  std::lock_guard lock(stats_mutex);
  stats.seconds += seconds;
}

std::string cache_tag(const std::string& formula, const KernelSet& set) {
  static const std::string build = [] {
    return "isocloud " ISOCLOUD_VERSION_TEXT "\nprogram " + file_identity("/proc/self/exe") + "\nmodule " +
           file_identity(module_file("isocloud_jit")) + "\nllvm " ISOCLOUD_LLVM_VERSION "\n" + cpu_description();
  }();
  return build + "kernels " + kernel_set_key(set) + "\nf " + formula;
}

}  // namespace isocloud::codegen
