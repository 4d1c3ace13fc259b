// Command-line words that CLI11 would take for options but are values.
#pragma once

#include <string>
#include <vector>

namespace isocloud::cli {

// The arguments after the program name, with a space put before each word
// that starts with '-' but is a formula ("-x^2 + 1", "-(x+y)"), so that it
// is read as a value; the formula parser skips the space. Words that look
// like options (--at, -D a=1, -v) are left alone.
std::vector<std::string> protect_formulas(int argc, const char* const* argv);

}  // namespace isocloud::cli
