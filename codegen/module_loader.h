// The parts of isocloud built as modules of their own and opened on first
// use (lib/isocloud/<name>.so beside the program): LLVM and OpenImageIO
// load hundreds of shared libraries between them, 0.05 s and 0.4 s of the
// dynamic loader's time, which commands that compile and write no image
// should not pay (issue 13, start-up).
#pragma once

#include <filesystem>
#include <string>

namespace isocloud::codegen {

// Opens the module `name` (as "isocloud_jit") once per process and returns
// the address of its function `entry`. Looked for in $ISOCLOUD_MODULE_DIR,
// then ../lib/isocloud beside the running program, then the build's and
// the installation's module folders. Throws std::runtime_error naming the
// module and the folders tried when it cannot be opened. Thread-safe.
void* module_entry(const std::string& name, const std::string& entry);

// The file module_entry opens for `name`, without opening it; empty when
// there is none.
std::filesystem::path module_file(const std::string& name);

}  // namespace isocloud::codegen
