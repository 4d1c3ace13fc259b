#include "isocloud/codegen/emit.h"

#include <unistd.h>

#include <stdexcept>

#include "c_source.h"
#include "llvm/object_writer.h"
#include "system.h"

namespace isocloud::codegen {

namespace fs = std::filesystem;

namespace {

// A temporary name beside `path`, renamed over it once complete.
fs::path temporary_beside(const fs::path& path) {
  return path.parent_path() / ("." + path.filename().string() + ".tmp" + std::to_string(getpid()));
}

void write(const KernelSources& sources, std::string_view name, std::string_view formula, EmitFormat format,
           const fs::path& path) {
  switch (format) {
    case EmitFormat::C: return write_text(path, c_source(sources, name, formula, every_kernel));
    case EmitFormat::Header: return write_text(path, c_header(name, formula));
    case EmitFormat::LlvmIr:
    case EmitFormat::Object: return llvm_backend::write_module(sources, name, format == EmitFormat::LlvmIr, path);
    case EmitFormat::SharedLibrary: {
      const fs::path object = path.string() + ".o";  // beside the temporary, removed in any case
      try {
        llvm_backend::write_module(sources, name, false, object);
        run_program({"cc", "-shared", "-o", path.string(), object.string(), "-lm"}, "link a shared library");
      } catch (...) {
        fs::remove(object);
        throw;
      }
      fs::remove(object);
      return;
    }
  }
}

}  // namespace

std::optional<EmitFormat> parse_emit_format(std::string_view name) {
  if (name == "c") return EmitFormat::C;
  if (name == "h") return EmitFormat::Header;
  if (name == "ll") return EmitFormat::LlvmIr;
  if (name == "obj") return EmitFormat::Object;
  if (name == "so") return EmitFormat::SharedLibrary;
  return std::nullopt;
}

void emit(ir::Graph& graph, ir::NodeId f, std::string_view name, std::string_view formula, EmitFormat format,
          const fs::path& path) {
  if (!is_c_identifier(name)) throw std::runtime_error("'" + std::string(name) + "' is not a C identifier");
  std::string safe_formula(formula);
  for (std::size_t at; (at = safe_formula.find("*/")) != std::string::npos;) safe_formula.replace(at, 2, "* /");
  const KernelSources sources = kernel_sources(graph, f, every_kernel);
  const fs::path temporary = temporary_beside(path);
  try {
    write(sources, name, safe_formula, format, temporary);
    fs::rename(temporary, path);
  } catch (const std::exception& e) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw std::runtime_error("cannot write '" + path.string() + "': " + e.what());
  }
}

}  // namespace isocloud::codegen
