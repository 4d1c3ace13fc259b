# isocloud_layer(<layer> SOURCES ... [DEPENDS ...] [PRIVATE_DEPENDS ...] [INTERNAL_HEADERS ...])
# defines the library of one layer folder: target isocloud_<layer> (alias
# isocloud::<layer>), whose public headers are included as
# "isocloud/<layer>/<file>.h", in the build tree and once installed.
#
# The layer rule is enforced here: each layer gets an include root of its own
# (build/include/<layer>) holding links to its public headers only, and a target
# sees the roots of the layers it depends on and no others. So an include of a
# layer above (or beside) fails to compile, and so does an include of another
# layer's internal header. A layer's own sources include its internal headers
# by their plain names ("plot_block.h", "llvm/target.h").
include_guard(GLOBAL)
include(${CMAKE_CURRENT_LIST_DIR}/warnings.cmake)

function(isocloud_layer layer)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS;INTERNAL_HEADERS")
  # The folder itself is a configure dependency: adding or removing a header
  # changes its time stamp, and the links are made again (a CONFIGURE_DEPENDS
  # glob would make every build re-check, and the launchers' staleness test fail).
  file(GLOB headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR})
  if(ARG_INTERNAL_HEADERS)
    list(REMOVE_ITEM headers ${ARG_INTERNAL_HEADERS})
  endif()
  set(root ${CMAKE_BINARY_DIR}/include/${layer})
  file(REMOVE_RECURSE ${root})
  file(MAKE_DIRECTORY ${root}/isocloud/${layer})
  foreach(header IN LISTS headers)
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${header} ${root}/isocloud/${layer}/${header} SYMBOLIC)
  endforeach()

  set(target isocloud_${layer})
  add_library(${target} ${ARG_SOURCES})
  add_library(isocloud::${layer} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  isocloud_warnings(${target})

  if(ISOCLOUD_INSTALL)
    install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isocloud/${layer})
    install(TARGETS ${target} EXPORT isocloudTargets
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  endif()
endfunction()

# isocloud_module(<name> SOURCES ... DEPENDS ...) defines a module that
# codegen/module_loader.h opens on first use: lib/isocloud/<name>.so in the
# build tree and once installed. It exports its entry points only (marked
# visibility("default")), so the static layers it links stay private to it.
function(isocloud_module name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES;DEPENDS")
  add_library(${name} MODULE ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${ISOCLOUD_MODULE_DIR}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS})
  target_link_options(${name} PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
  isocloud_warnings(${name})
  set_property(GLOBAL APPEND PROPERTY ISOCLOUD_MODULES ${name})
  if(ISOCLOUD_INSTALL)
    install(TARGETS ${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/isocloud)
  endif()
endfunction()

# The modules are built with every program, which opens them at run time.
function(isocloud_needs_modules target)
  add_dependencies(${target} isocloud_jit isocloud_images)
endfunction()
