#include "isocloud/codegen/emit.h"

#include <stdexcept>
#include <string>

#include "c_source.h"
#include "isocloud/codegen/output_file.h"
#include "jit_module.h"
#include "system.h"

namespace isocloud::codegen {

namespace fs = std::filesystem;

namespace {

void link_shared_library(const KernelSources& sources, std::string_view name, const fs::path& library) {
  link_objects({jit_module().module_bytes(sources, every_kernel, name, false, "")}, library);
}

std::string text_of(const KernelSources& sources, std::string_view name, std::string_view formula, EmitFormat format) {
  switch (format) {
    case EmitFormat::C: return c_source(sources, name, formula, every_kernel);
    case EmitFormat::Header: return c_header(name, formula);
    case EmitFormat::LlvmIr:
    case EmitFormat::Object: return jit_module().module_bytes(sources, every_kernel, name, format == EmitFormat::LlvmIr, "");
    case EmitFormat::SharedLibrary: break;
  }
  throw std::logic_error("a shared library is linked, not written as text");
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
  if (const std::string problem = kernel_name_problem(name); !problem.empty())
    throw std::runtime_error(problem);
  std::string safe_formula(formula);
  for (std::size_t at; (at = safe_formula.find("*/")) != std::string::npos;) safe_formula.replace(at, 2, "* /");
  const KernelSources sources = kernel_sources(graph, f, every_kernel);
  if (format == EmitFormat::SharedLibrary && path == "-")
    throw std::runtime_error("a shared library cannot be written to standard output (-o -): give it a file name");
  if (format != EmitFormat::SharedLibrary) {
    // Made before the file is opened: a formula the JIT refuses is no write error.
    const std::string bytes = text_of(sources, name, safe_formula, format);
    write_output(path, bytes);
    return;
  }
  OutputFile out(path);
  try {
    link_shared_library(sources, name, out.staging_path());
    out.commit();
  } catch (const OutputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    out.fail(e.what());
  }
}

}  // namespace isocloud::codegen
