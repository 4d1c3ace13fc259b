// What codegen asks of the system: running a program (the C compiler, the linker).
// Files are written by output_file.h.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace isocloud::codegen {

// Runs argv[0] (found on PATH) with the arguments argv and waits for it.
// Throws std::runtime_error, naming `purpose` ("link a shared library"), if it
// cannot be started or does not exit with status 0. A signal that ends this
// process while the child runs kills the child first (temporaries.h).
void run_program(const std::vector<std::string>& argv, const std::string& purpose);

// Links the object files `objects` (their bytes) into the shared library
// `library` with ld (binutils), through temporary files in $TMPDIR. Throws
// std::runtime_error with the reason.
void link_objects(const std::vector<std::string>& objects, const std::filesystem::path& library);

}  // namespace isocloud::codegen
