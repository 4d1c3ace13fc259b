// Surface files (*.surf): a header of `key: value` lines, a line `---`, then
// the formula with its definitions. The format is in docs/surface-files.md.
#pragma once

#include <filesystem>

#include "isocloud/parser/surface.h"

namespace isocloud::parser {

// A viewing box: "lo hi" (a cube) or "x0 x1 y0 y1 z0 z1", separated by spaces
// or commas, each a constant expression; source->text[span]. Throws
// FormulaError positioned in the source.
Box parse_box(const SourcePtr& source, Span span);

// Reads and checks a surface file. Throws FormulaError for a malformed header
// (positioned in the file) and std::runtime_error when the file cannot be read.
// The formula itself is parsed later, by build().
Surface read_surface_file(const std::filesystem::path& path);

// The same for text already in memory; `default_name` is used when the
// header has no name line.
Surface parse_surface_file(const SourcePtr& text, const std::string& default_name);

}  // namespace isocloud::parser
