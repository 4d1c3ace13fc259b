#include "isocloud/codegen/module_loader.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace isocloud::codegen {

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> module_folders() {
  std::vector<fs::path> folders;
  if (const char* dir = std::getenv("ISOCLOUD_MODULE_DIR"); dir != nullptr && *dir != '\0') folders.emplace_back(dir);
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  if (!error) folders.push_back(program.parent_path().parent_path() / "lib" / "isocloud");
  folders.emplace_back(ISOCLOUD_MODULE_BUILD_DIR);
  folders.emplace_back(ISOCLOUD_MODULE_INSTALL_DIR);
  return folders;
}

void* open_module(const std::string& name) {
  std::string tried;
  for (const fs::path& folder : module_folders()) {
    const fs::path file = folder / (name + ".so");
    if (!fs::exists(file)) {
      tried += "\n  " + file.string() + " (missing)";
      continue;
    }
    if (void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL)) return handle;
    tried += "\n  " + file.string() + " (" + dlerror() + ")";
  }
  throw std::runtime_error("cannot open isocloud's module " + name + "; tried:" + tried);
}

}  // namespace

fs::path module_file(const std::string& name) {
  for (const fs::path& folder : module_folders())
    if (fs::exists(folder / (name + ".so"))) return folder / (name + ".so");
  return {};
}

void* module_entry(const std::string& name, const std::string& entry) {
  static std::mutex mutex;
  static std::map<std::string, void*> opened;  // modules stay open until exit: their code is in use
  std::lock_guard lock(mutex);
  void*& handle = opened[name];
  if (handle == nullptr) handle = open_module(name);
  void* address = dlsym(handle, entry.c_str());
  if (address == nullptr) throw std::runtime_error("isocloud's module " + name + " lacks " + entry);
  return address;
}

}  // namespace isocloud::codegen
