find_package(doctest CONFIG REQUIRED)
include(doctest)

add_library(isocloud_test_support STATIC
  support/main.cpp support/random_expressions.cpp support/finite_difference.cpp support/library.cpp
  support/run_command.cpp support/view_server.cpp)
target_include_directories(isocloud_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isocloud_test_support PUBLIC isocloud::parser isocloud::ir doctest::doctest)
target_compile_definitions(isocloud_test_support PUBLIC
  ISOCLOUD_SOURCE_SURFACES="${PROJECT_SOURCE_DIR}/examples/surfaces"
  ISOCLOUD_PROGRAM="$<TARGET_FILE:isocloud>")
isocloud_warnings(isocloud_test_support)

# Tests compile afresh: thousands of random expressions would each be
# linked into a kernel cache entry. The kernel cache's own tests turn it on,
# in folders of their own; this one stays the build's, never the user's.
set(isocloud_test_environment "ISOCLOUD_NO_CACHE=1;XDG_CACHE_HOME=${CMAKE_BINARY_DIR}/test-cache")

# isocloud_test(<name> <sources>...): one doctest program, each TEST_CASE a ctest test.
# A ';' in a test's name would split it into two ctest tests that match no
# TEST_CASE and so run nothing, silently: such names are refused here.
function(isocloud_test name)
  foreach(source IN LISTS ARGN)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${source} split REGEX "TEST_CASE\\(\"[^\"]*;")
    if(split)
      message(FATAL_ERROR "${source}: a TEST_CASE name with ';' would run as no test: ${split}")
    endif()
  endforeach()
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE isocloud_test_support)
  isocloud_warnings(${name})
  isocloud_needs_modules(${name})
  doctest_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES ENVIRONMENT "${isocloud_test_environment}")
endfunction()

isocloud_test(ir_tests ir_graph_test.cpp ir_interpreter_test.cpp ir_derivative_test.cpp ir_curvature_test.cpp ir_sign_form_test.cpp
  ir_printer_test.cpp ir_domain_test.cpp)
isocloud_test(parser_tests parser_grammar_test.cpp parser_errors_test.cpp parser_surface_test.cpp
  library_surfaces_test.cpp parser_named_surface_test.cpp)
isocloud_test(codegen_tests codegen_jit_test.cpp codegen_interval_test.cpp codegen_ray_kernel_test.cpp)
target_link_libraries(codegen_tests PRIVATE isocloud::codegen)
isocloud_test(conformance_tests codegen_conformance_test.cpp)
target_link_libraries(conformance_tests PRIVATE isocloud::codegen)
isocloud_test(polynomial_tests codegen_polynomial_test.cpp)
target_link_libraries(polynomial_tests PRIVATE isocloud::codegen)
isocloud_test(runtime_tests runtime_engine_test.cpp runtime_curve_test.cpp runtime_rules_test.cpp runtime_digest_test.cpp
  runtime_undefined_values_test.cpp)
target_link_libraries(runtime_tests PRIVATE isocloud::runtime)
isocloud_test(mesh_tests runtime_mesh_test.cpp runtime_mesh_files_test.cpp render_mesh_image_test.cpp)
target_link_libraries(mesh_tests PRIVATE isocloud::render)
# isocloud mesh's files, checked by a checker of their own (tests/mesh/mesh_check.py),
# Open3D and scikit-image's marching cubes, in Debian's python3.
foreach(suite IN ITEMS test_mesh_check test_meshes)
  add_test(NAME "mesh: ${suite}" COMMAND /usr/bin/python3 -m unittest -v ${suite} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/mesh)
  set_tests_properties("mesh: ${suite}" PROPERTIES TIMEOUT 600
    ENVIRONMENT "ISOCLOUD=$<TARGET_FILE:isocloud>;PYTHONDONTWRITEBYTECODE=1;${isocloud_test_environment}")
endforeach()
isocloud_test(fidelity_tests runtime_fidelity_test.cpp)
target_link_libraries(fidelity_tests PRIVATE isocloud::runtime)
isocloud_test(backend_agreement_tests backend_agreement_test.cpp)
target_link_libraries(backend_agreement_tests PRIVATE isocloud::runtime)
isocloud_test(render_tests render_test.cpp render_camera_test.cpp render_contours_test.cpp render_raycast_test.cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
target_link_libraries(render_tests PRIVATE isocloud::scene PkgConfig::OIIO)
isocloud_test(scene_tests scene_session_test.cpp scene_explode_test.cpp scene_contours_test.cpp
              scene_curvature_test.cpp scene_raycast_test.cpp)
target_link_libraries(scene_tests PRIVATE isocloud::scene)
isocloud_test(output_tests output_file_test.cpp)
target_link_libraries(output_tests PRIVATE isocloud::codegen)
isocloud_test(emit_tests emit_test.cpp)
target_link_libraries(emit_tests PRIVATE isocloud::codegen)
target_compile_definitions(emit_tests PRIVATE ISOCLOUD_CONSUMER_C="${PROJECT_SOURCE_DIR}/examples/consumer/consumer.c")
add_dependencies(emit_tests isocloud)
isocloud_test(cli_tests cli_test.cpp points_command_test.cpp render_command_test.cpp curves_command_test.cpp
              contour_command_test.cpp output_command_test.cpp kernel_cache_test.cpp)
add_dependencies(cli_tests isocloud)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json 3 CONFIG REQUIRED)
target_link_libraries(isocloud_test_support PUBLIC PkgConfig::HTTPLIB)
isocloud_test(viewer_tests view_server_test.cpp)
target_link_libraries(viewer_tests PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(viewer_tests isocloud)
# The viewer page in Debian's Chromium, headless, driven by playwright-core
# (web/node_modules) from node's test runner.
find_program(ISOCLOUD_NODE node REQUIRED)
add_test(NAME "browser: the viewer page in headless Chromium"
  COMMAND ${ISOCLOUD_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/web/
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties("browser: the viewer page in headless Chromium" PROPERTIES TIMEOUT 600
  ENVIRONMENT "ISOCLOUD=$<TARGET_FILE:isocloud>;CHROMIUM=/usr/bin/chromium;NODE_PATH=${PROJECT_SOURCE_DIR}/web/node_modules;${isocloud_test_environment}")
add_subdirectory(layering)
# Sanitizer builds are not meant to be installed: a consumer would need the sanitizer runtime.
if(NOT ISOCLOUD_SANITIZE)
  isocloud_test(install_tests install_test.cpp)
  target_compile_definitions(install_tests PRIVATE ISOCLOUD_BUILD_DIR="${PROJECT_BINARY_DIR}"
    ISOCLOUD_CONSUMER_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/install_consumer")
endif()

# The parser fuzzer, built with clang-19 as a project of its own and run for
# a bounded time from a fixed seed (so that a run is repeatable): any crash,
# hang or sanitizer report fails the test.
if(ISOCLOUD_FUZZ)
  include(ExternalProject)
  find_program(ISOCLOUD_CLANGXX clang++-19 REQUIRED)
  set(fuzz_dir ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
  ExternalProject_Add(fuzz_parser_build
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz
    BINARY_DIR ${fuzz_dir}
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${ISOCLOUD_CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
      -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    INSTALL_COMMAND ""
    EXCLUDE_FROM_ALL OFF)
  # Rebuild the fuzzer when the code it covers changes.
  file(GLOB fuzzed_sources ${PROJECT_SOURCE_DIR}/ir/*.cpp ${PROJECT_SOURCE_DIR}/ir/*.h
    ${PROJECT_SOURCE_DIR}/parser/*.cpp ${PROJECT_SOURCE_DIR}/parser/*.h ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/*)
  ExternalProject_Add_StepDependencies(fuzz_parser_build build ${fuzzed_sources})
  file(MAKE_DIRECTORY ${fuzz_dir}/corpus)
  add_test(NAME "fuzz: parser for 30 s"
    COMMAND ${fuzz_dir}/fuzz_parser -seed=1 -max_total_time=30 -timeout=5 -rss_limit_mb=2048 -max_len=512
      -dict=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/formula.dict -print_final_stats=1
      ${fuzz_dir}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
endif()
