find_package(doctest CONFIG REQUIRED)
include(doctest)

add_library(isocloud_test_support STATIC
  support/main.cpp support/random_expressions.cpp support/finite_difference.cpp support/library.cpp
  support/run_command.cpp)
target_include_directories(isocloud_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isocloud_test_support PUBLIC isocloud::parser isocloud::ir doctest::doctest)
target_compile_definitions(isocloud_test_support PUBLIC
  ISOCLOUD_SOURCE_SURFACES="${PROJECT_SOURCE_DIR}/examples/surfaces"
  ISOCLOUD_PROGRAM="$<TARGET_FILE:isocloud>")
isocloud_warnings(isocloud_test_support)

# isocloud_test(<name> <sources>...): one doctest program, each TEST_CASE a ctest test.
function(isocloud_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE isocloud_test_support)
  isocloud_warnings(${name})
  doctest_discover_tests(${name} TEST_PREFIX "${name}: ")
endfunction()

isocloud_test(ir_tests ir_graph_test.cpp ir_interpreter_test.cpp ir_derivative_test.cpp ir_curvature_test.cpp
  ir_printer_test.cpp)
isocloud_test(parser_tests parser_grammar_test.cpp parser_errors_test.cpp parser_surface_test.cpp
  library_surfaces_test.cpp)
isocloud_test(cli_tests cli_test.cpp)
add_dependencies(cli_tests isocloud)
