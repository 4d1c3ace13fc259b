# The parser fuzzer: a project of its own, because libFuzzer needs clang while
# the main build uses the system compiler. tests/CMakeLists.txt builds it as an
# external project and runs it for a bounded time as one of the tests.
cmake_minimum_required(VERSION 3.25)
project(isocloud_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include(GNUInstallDirs)
set(ISOCLOUD_INSTALL OFF)
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH tests_dir)
cmake_path(GET tests_dir PARENT_PATH ISOCLOUD_ROOT)
include(${ISOCLOUD_ROOT}/cmake/isocloud_layer.cmake)

add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
add_link_options(-fsanitize=address,undefined)

add_subdirectory(${ISOCLOUD_ROOT}/ir ir)
add_subdirectory(${ISOCLOUD_ROOT}/parser parser)

add_executable(fuzz_parser fuzz_parser.cpp)
target_link_libraries(fuzz_parser PRIVATE isocloud::parser isocloud::ir)
target_link_options(fuzz_parser PRIVATE -fsanitize=fuzzer)
