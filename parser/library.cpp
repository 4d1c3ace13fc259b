#include "isocloud/parser/library.h"

#include <algorithm>
#include <set>
#include <system_error>

#include "isocloud/parser/lexer.h"
#include "isocloud/parser/parser.h"
#include "isocloud/parser/suggest.h"
#include "isocloud/parser/surface_file.h"

namespace isocloud::parser {

namespace fs = std::filesystem;

SurfaceLibrary::SurfaceLibrary(std::vector<fs::path> folders) : folders_(std::move(folders)) {}

std::optional<fs::path> SurfaceLibrary::find(std::string_view name) const {
  if (name.empty() || name.find('/') != std::string_view::npos || name.find('.') != std::string_view::npos)
    return std::nullopt;
  for (const fs::path& folder : folders_) {
    const fs::path file = folder / (std::string(name) + ".surf");
    std::error_code error;
    if (fs::is_regular_file(file, error)) return file;
  }
  return std::nullopt;
}

std::vector<std::string> SurfaceLibrary::names() const {
  std::set<std::string> names;
  for (const fs::path& folder : folders_) {
    std::error_code error;
    for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
      if (it->path().extension() == ".surf" && it->is_regular_file(error)) names.insert(it->path().stem().string());
    }
  }
  return {names.begin(), names.end()};
}

namespace {

// A path is taken as a file only when it says so, since "x/2" is a formula.
bool names_surface_file(std::string_view argument) {
  return argument.ends_with(".surf") || argument.starts_with("/") || argument.starts_with("./") ||
         argument.starts_with("../");
}

bool usable_in_formula(std::string_view word, const std::vector<Override>& overrides) {
  if (is_reserved_name(word)) return true;
  return std::any_of(overrides.begin(), overrides.end(), [&](const Override& o) { return o.name == word; });
}

// The box and view of the first surface the formula names, if it names one
// that exists (a wrong name is reported when the formula is built).
void adopt_named_box(Surface& surface, const SurfaceLibrary& library) {
  std::vector<Token> tokens;
  try {
    tokens = tokenize(surface.text, surface.formula.begin, surface.formula.end);
  } catch (const FormulaError&) {
    return;
  }
  for (const Token& t : tokens) {
    if (t.kind != TokenKind::SurfaceName) continue;
    try {
      const Surface named = named_surface(library, surface.text, t.span);
      surface.box = named.box;
      surface.view = named.view;
      surface.box_from_named_surface = true;
    } catch (const std::exception&) {
    }
    return;
  }
}

}  // namespace

Surface named_surface(const SurfaceLibrary& library, const SourcePtr& source, Span reference) {
  const std::string_view text = std::string_view(source->text).substr(reference.begin, reference.end - reference.begin);
  const bool quoted = text.size() > 1 && text[1] == '"';
  const std::string name(quoted ? text.substr(2, text.size() - 3) : text.substr(1));
  if (quoted) {
    if (!library.reads_files()) throw FormulaError(source, reference, "surface files are not read here: name a library surface");
    std::error_code error;
    if (!fs::is_regular_file(fs::path(name), error))
      throw FormulaError(source, reference, "no surface file '" + name + "'");
    try {
      return read_surface_file(fs::path(name));
    } catch (const FormulaError&) {
      throw;
    } catch (const std::exception& e) {
      throw FormulaError(source, reference, e.what());
    }
  }
  if (const auto file = library.find(name)) return read_surface_file(*file);
  std::string message = "unknown surface '" + name + "'";
  if (const auto near = nearest_name(name, library.names())) message += "; did you mean '@" + *near + "'?";
  throw FormulaError(source, reference, message + " ('isocloud list' shows them all)");
}

Surface resolve_surface(std::string_view argument, const SurfaceLibrary& library,
                        const std::vector<Override>& overrides) {
  if (const auto file = library.find(argument)) return read_surface_file(*file);
  if (names_surface_file(argument)) {
    if (!library.reads_files())
      throw std::runtime_error("surface files are not read here ('" + std::string(argument) + "'): name a library surface");
    std::error_code error;
    if (!fs::is_regular_file(fs::path(argument), error))
      throw std::runtime_error("no surface file '" + std::string(argument) + "'");
    return read_surface_file(fs::path(argument));
  }
  if (is_identifier(argument) && !usable_in_formula(argument, overrides)) {
    if (const auto near = nearest_name(argument, library.names())) {
      const SourcePtr text = make_source("formula", std::string(argument));
      throw FormulaError(text, {0, argument.size()},
                         "unknown surface '" + std::string(argument) + "'; did you mean '" + *near +
                             "'? ('isocloud list' shows them all)");
    }
  }
  Surface surface = formula_surface(std::string(argument), overrides);
  adopt_named_box(surface, library);
  return surface;
}

}  // namespace isocloud::parser
