// isocloud compile FORMULA --name NAME --emit c|h|ll|obj|so -o PATH: the
// evaluators written out for other tools (docs/c-interface.md).
#include <iostream>
#include <memory>

#include "commands.h"
#include "scene_options.h"
#include "command_support.h"
#include "isocloud/codegen/emit.h"
#include "isocloud/ir/printer.h"

namespace isocloud::cli {

namespace {

struct CompileOptions {
  scene::SurfaceSource formula;
  std::string name;
  std::string format;
  std::string output;
  bool header = false;
};

std::filesystem::path header_beside(const std::string& output) {
  std::filesystem::path header = output;
  return header.replace_extension(".h");
}

void run_compile(const CompileOptions& options) {
  if (options.header && options.output == "-")
    throw std::runtime_error("--header needs a file name for -o, not standard output (-)");
  if (options.header) refuse_same_output("-o", options.output, "--header", header_beside(options.output).string());
  scene::Session session = make_session();
  const scene::LoadedSurface& f = session.load(options.formula);
  ir::Graph& graph = session.graph();
  const std::string text = ir::to_formula(graph, f.root, " ");
  const auto format = *codegen::parse_emit_format(options.format);
  codegen::emit(graph, f.root, options.name, text, format, options.output);
  if (options.header) codegen::emit(graph, f.root, options.name, text, codegen::EmitFormat::Header, header_beside(options.output));
}

}  // namespace

void add_compile_command(CLI::App& app) {
  auto options = std::make_shared<CompileOptions>();
  CLI::App* command = app.add_subcommand("compile", "Write the compiled evaluators as C, LLVM IR, object or shared library");
  add_surface_options(*command, options->formula);
  command->add_option("--name", options->name, "the C name of the functions (NAME, NAME_batch, NAME_grad, ...)")
      ->required();
  command->add_option("--emit", options->format, "c: C source, h: its header, ll: LLVM IR, obj: object file, so: shared library")
      ->check(CLI::IsMember({"c", "h", "ll", "obj", "so"}))
      ->required();
  command->add_option("-o,--output", options->output, "the file to write (- for standard output, except --emit so)")->required();
  command->add_flag("--header", options->header, "also write the C header beside the output (PATH with .h)");
  command->callback([options] { run_compile(*options); });
}

}  // namespace isocloud::cli
