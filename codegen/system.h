// What codegen asks of the system: running a program (the C compiler) and
// writing a file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace isocloud::codegen {

// Runs argv[0] (found on PATH) with the arguments argv and waits for it.
// Throws std::runtime_error, naming `purpose` ("link a shared library"), if it
// cannot be started or does not exit with status 0.
void run_program(const std::vector<std::string>& argv, const std::string& purpose);

// Writes `text` to `path`. Throws std::runtime_error with the system's reason.
void write_text(const std::filesystem::path& path, const std::string& text);

}  // namespace isocloud::codegen
