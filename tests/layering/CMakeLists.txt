# The layer rule, tested: probes built on demand by ctest (never by `all`),
# with the include paths that a layer's own targets get. The two that break
# the rule must fail with the header not found; the one that keeps it must build.
add_library(layering_upward OBJECT EXCLUDE_FROM_ALL upward_include.cpp)
target_link_libraries(layering_upward PRIVATE isocloud::runtime)
add_library(layering_internal OBJECT EXCLUDE_FROM_ALL internal_include.cpp)
target_link_libraries(layering_internal PRIVATE isocloud::scene)
add_library(layering_downward OBJECT EXCLUDE_FROM_ALL downward_include.cpp)
target_link_libraries(layering_downward PRIVATE isocloud::scene)

# expected: a pattern the build's output must show; none: the build must succeed.
function(layering_test name target)
  add_test(NAME "layering: ${name}" COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ${target})
  set_tests_properties("layering: ${name}" PROPERTIES RESOURCE_LOCK build_tree)
  if(ARGC GREATER 2)
    set_tests_properties("layering: ${name}" PROPERTIES PASS_REGULAR_EXPRESSION "${ARGV2}")
  endif()
endfunction()
layering_test("an upward include does not compile" layering_upward "isocloud/render/renderer.h: No such file")
layering_test("another layer's internal header does not compile" layering_internal "isocloud/runtime/plot_block.h: No such file")
layering_test("includes of lower layers compile" layering_downward)
