// `isocloud compile`: the evaluators of kernels.h written to a file for other
// tools, as C source, its header, LLVM IR, an object file or a shared library.
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>

#include "isocloud/ir/graph.h"

namespace isocloud::codegen {

enum class EmitFormat { C, Header, LlvmIr, Object, SharedLibrary };

// "c", "h", "ll", "obj", "so".
std::optional<EmitFormat> parse_emit_format(std::string_view name);

// Writes the evaluators of f, with functions named from `name` (a C
// identifier), to `path`; `formula` goes into a comment. Object code is for
// the host CPU. A shared library is linked by the system linker (ld).
// `path` is an output as output_file.h takes it ("-" is standard output,
// except for a shared library). Throws std::runtime_error.
void emit(ir::Graph& graph, ir::NodeId f, std::string_view name, std::string_view formula, EmitFormat format,
          const std::filesystem::path& path);

}  // namespace isocloud::codegen
