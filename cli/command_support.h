// What the commands share beyond the scene options: the surface library,
// a session over it, and how numbers and durations are printed.
#pragma once

#include <string>

#include "isocloud/parser/library.h"
#include "isocloud/scene/session.h"

namespace isocloud::cli {

// The surface folders: $ISOCLOUD_SURFACE_PATH (colon-separated), the installed
// share/isocloud/surfaces next to the program, then the source tree's examples.
parser::SurfaceLibrary standard_library();

// A session over the standard library with `threads` threads (0: all cores).
scene::Session make_session(int threads = 0);

// Numbers as printed by the commands: 15 significant digits.
std::string format_value(double value);

// Durations as the commands report them: milliseconds' precision.
std::string format_seconds(double seconds);

// What compiling cost this process (codegen/kernel_cache.h), for summaries:
// "compile 0.150 s", with "(from the kernel cache)" where the cache served
// every kernel set, or "(1 of 3 from the kernel cache)".
std::string compile_text();
// Throws, naming both options, where two outputs of one command would be
// the same file (the second would replace the first).
void refuse_same_output(const std::string& first_option, const std::string& first, const std::string& second_option,
                        const std::string& second);

// "H of R rays hit, S segments[, L searches stopped at the work limit]".
std::string ray_stats_text(const render::RayStats& rays);

}  // namespace isocloud::cli
