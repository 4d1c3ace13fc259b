// cmake --install gives a program, libraries, headers and a CMake package
// that another project can find_package(isocloud) and link.
#include <doctest/doctest.h>

#include <filesystem>
#include <unistd.h>

#include "support/run_command.h"

using isocloud::testing::run_command;
using isocloud::testing::shell_quote;

TEST_CASE("an installed isocloud is found and linked by another CMake project") {
  const std::filesystem::path work =
      std::filesystem::temp_directory_path() / ("isocloud-install-" + std::to_string(getpid()));
  std::filesystem::remove_all(work);
  const std::string prefix = (work / "prefix").string();
  const std::string quiet = " > " + shell_quote((work / "log").string()) + " 2>&1";
  std::filesystem::create_directories(work);

  REQUIRE(run_command("cmake --install " + shell_quote(ISOCLOUD_BUILD_DIR) + " --prefix " + shell_quote(prefix) + quiet)
              .status == 0);
  CHECK(std::filesystem::exists(prefix + "/bin/isocloud"));
  CHECK(std::filesystem::exists(prefix + "/include/isocloud/ir/graph.h"));
  CHECK(std::filesystem::exists(prefix + "/share/isocloud/surfaces/steiner.surf"));

  const std::string build = (work / "consumer").string();
  REQUIRE(run_command("cmake -S " + shell_quote(ISOCLOUD_CONSUMER_SOURCE) + " -B " + shell_quote(build) +
                      " -DCMAKE_PREFIX_PATH=" + shell_quote(prefix) + quiet)
              .status == 0);
  REQUIRE(run_command("cmake --build " + shell_quote(build) + quiet).status == 0);
  CHECK(run_command(shell_quote(build + "/consumer")).out == "3*x^2*y = 60\n");
  CHECK(run_command(shell_quote(prefix + "/bin/isocloud") + " eval steiner --at 0.3,0.2,0.1").out == "-0.0011\n");
  std::filesystem::remove_all(work);
}
