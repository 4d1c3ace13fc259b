cmake_minimum_required(VERSION 3.25)
project(isocloud VERSION 0.1.0 DESCRIPTION "Point clouds of hard implicit surfaces" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ISOCLOUD_WERROR "Treat compiler warnings as errors" OFF)
option(ISOCLOUD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ISOCLOUD_TESTS "Build the test suite" ON)
option(ISOCLOUD_FUZZ "Build the parser fuzzer with clang-19 (libFuzzer) as part of the tests" ON)
option(ISOCLOUD_NATIVE "Compile for this machine's CPU (-march=native); off for a portable build" ON)
set(ISOCLOUD_INSTALL ON)

include(GNUInstallDirs)
set(ISOCLOUD_MODULE_DIR ${CMAKE_BINARY_DIR}/lib/isocloud)
include(cmake/isocloud_layer.cmake)

# The engine's loops use the widest vectors of the CPU that builds it, as
# the JIT's kernels do (issue 13: 2-40% off the engine's time). No
# contraction into fused multiply-adds, which -march=native would allow:
# the C++ code rounds every operation as the JIT and the emitted C do, and
# the points stay the same bits as a portable build's (docs/backends.md).
add_compile_options(-ffp-contract=off)
if(ISOCLOUD_NATIVE)
  add_compile_options(-march=native)
  # ccache hashes "-march=native" as written, not the CPU it stands for: the
  # target it resolves to goes into every compile line, so that a cache shared
  # between machines never hands one CPU's objects to another.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -march=native -Q --help=target
    OUTPUT_VARIABLE native_target ERROR_QUIET)
  string(MD5 native_target "${native_target}")
  add_compile_definitions(ISOCLOUD_NATIVE_TARGET=${native_target})
endif()

if(ISOCLOUD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(CLI11 CONFIG REQUIRED)
find_package(LLVM 19.1 CONFIG REQUIRED HINTS /usr/lib/llvm-19/lib/cmake/llvm)

# Layers, lowest first: each uses only those above it in this list.
add_subdirectory(ir)
add_subdirectory(parser)
add_subdirectory(codegen)
add_subdirectory(runtime)
add_subdirectory(render)
add_subdirectory(scene)
add_subdirectory(cli)
add_subdirectory(bench)

install(DIRECTORY examples/surfaces/ DESTINATION ${CMAKE_INSTALL_DATADIR}/isocloud/surfaces
  FILES_MATCHING PATTERN "*.surf")
include(cmake/package.cmake)

if(ISOCLOUD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
