#include "jit_module.h"

#include <bit>

#include "isocloud/codegen/module_loader.h"

namespace isocloud::codegen {

const JitModule& jit_module() {
  using Entry = const JitModule* (*)();
  static const JitModule* module = std::bit_cast<Entry>(module_entry("isocloud_jit", jit_module_entry))();
  return *module;
}

}  // namespace isocloud::codegen
