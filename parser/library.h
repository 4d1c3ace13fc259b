// The library of named surfaces: the *.surf files of a list of folders.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "isocloud/parser/surface.h"

namespace isocloud::parser {

class SurfaceLibrary {
 public:
  // Earlier folders take precedence when two hold a surface of the same name.
  explicit SurfaceLibrary(std::vector<std::filesystem::path> folders);

  // The file of the surface called `name` (its file name without .surf).
  std::optional<std::filesystem::path> find(std::string_view name) const;
  // Every surface name, sorted.
  std::vector<std::string> names() const;
  const std::vector<std::filesystem::path>& folders() const { return folders_; }
  // Whether a formula may name surface files by path (@"file.surf", or the
  // path as the formula argument): yes unless refused, as a server open to
  // other machines refuses them, since it would read any file it is sent.
  bool reads_files() const { return reads_files_; }
  void refuse_files() { reads_files_ = false; }

 private:
  std::vector<std::filesystem::path> folders_;
  bool reads_files_ = true;
};

// The surface that `@name` (a library surface) or `@"path.surf"` at
// source->text[reference] names. Throws FormulaError positioned there when
// there is none (suggesting the nearest library name) or the file is unreadable.
Surface named_surface(const SurfaceLibrary& library, const SourcePtr& source, Span reference);

// What a formula argument means: the name of a library surface, the path of a
// surface file, or else a formula. A single word that is neither a surface
// nor a name the formula could use is reported as an unknown surface, with
// the nearest surface name suggested. A formula that names surfaces (@name)
// takes the box and view of the first one it names (box_from_named_surface).
Surface resolve_surface(std::string_view argument, const SurfaceLibrary& library,
                        const std::vector<Override>& overrides);

}  // namespace isocloud::parser
