// isocloud list: the named surfaces of the library.
#include <algorithm>
#include <iostream>
#include <memory>

#include "commands.h"
#include "command_support.h"
#include "isocloud/parser/surface_file.h"

namespace isocloud::cli {

void list_surfaces(std::ostream& out, bool verbose) {
  const parser::SurfaceLibrary library = standard_library();
  const std::vector<std::string> names = library.names();
  std::size_t width = 0;
  for (const std::string& name : names) width = std::max(width, name.size());
  bool all_read = true;
  for (const std::string& name : names) {
    try {
      const parser::Surface s = parser::read_surface_file(*library.find(name));
      out << name << std::string(width + 2 - name.size(), ' ') << s.title << "\n";
      if (verbose && !s.description.empty()) out << std::string(width + 2, ' ') << s.description << "\n";
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      all_read = false;
    }
  }
  if (!all_read) throw std::runtime_error("some surface files could not be read");
}

void add_list_command(CLI::App& app) {
  auto verbose = std::make_shared<bool>(false);
  CLI::App* command = app.add_subcommand("list", "List the named surfaces");
  command->add_flag("-v,--verbose", *verbose, "also print each surface's description");
  command->callback([verbose] { list_surfaces(std::cout, *verbose); });
}

}  // namespace isocloud::cli
