#include "command_support.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "isocloud/codegen/kernel_cache.h"

namespace isocloud::cli {

namespace fs = std::filesystem;

parser::SurfaceLibrary standard_library() {
  std::vector<fs::path> folders;
  if (const char* path = std::getenv("ISOCLOUD_SURFACE_PATH")) {
    std::string list = path;
    for (std::size_t start = 0; start <= list.size();) {
      const std::size_t colon = std::min(list.find(':', start), list.size());
      if (colon > start) folders.emplace_back(list.substr(start, colon - start));
      start = colon + 1;
    }
  }
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  if (!error) folders.push_back(program.parent_path().parent_path() / "share" / "isocloud" / "surfaces");
  folders.emplace_back(ISOCLOUD_SOURCE_SURFACES);
  return parser::SurfaceLibrary(std::move(folders));
}

scene::Session make_session(int threads) { return scene::Session(standard_library(), threads); }

std::string format_value(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.15g", value);
  return buffer;
}

std::string format_seconds(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f s", seconds);
  return buffer;
}

std::string compile_text() {
  const codegen::CompileStats stats = codegen::compile_stats();
  std::string text = "compile " + format_seconds(stats.seconds);
  if (stats.cache_hits > 0 && stats.compiled == 0) return text + " (from the kernel cache)";
  if (stats.cache_hits > 0)
    return text + " (" + std::to_string(stats.cache_hits) + " of " + std::to_string(stats.cache_hits + stats.compiled) +
           " from the kernel cache)";
  return text;
}

std::string ray_stats_text(const render::RayStats& rays) {
  std::string text = std::to_string(rays.hits) + " of " + std::to_string(rays.rays) + " rays hit, " +
                     std::to_string(rays.work.segments) + " segments";
  if (rays.work.at_limit > 0) text += ", " + std::to_string(rays.work.at_limit) + " searches stopped at the work limit";
  return text;
}

void refuse_same_output(const std::string& first_option, const std::string& first, const std::string& second_option,
                        const std::string& second) {
  std::error_code error;
  const std::filesystem::path a = std::filesystem::weakly_canonical(std::filesystem::absolute(first), error);
  const std::filesystem::path b = std::filesystem::weakly_canonical(std::filesystem::absolute(second), error);
  if (!error && a == b)
    throw std::runtime_error(first_option + " and " + second_option + " name the same file '" + second +
                             "': the second would replace the first");
}

}  // namespace isocloud::cli
