# isocloud_layer(<layer> SOURCES ... [DEPENDS ...]) defines the library of one
# layer folder: target isocloud_<layer> (alias isocloud::<layer>), whose
# headers are included as "isocloud/<layer>/<file>.h" both in the build tree
# (through a symbolic link in the binary dir) and once installed.
include_guard(GLOBAL)
include(${CMAKE_CURRENT_LIST_DIR}/warnings.cmake)

set(ISOCLOUD_INCLUDE_ROOT ${CMAKE_BINARY_DIR}/include)

function(isocloud_layer layer)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS")
  file(MAKE_DIRECTORY ${ISOCLOUD_INCLUDE_ROOT}/isocloud)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${ISOCLOUD_INCLUDE_ROOT}/isocloud/${layer} SYMBOLIC)

  set(target isocloud_${layer})
  add_library(${target} ${ARG_SOURCES})
  add_library(isocloud::${layer} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${ISOCLOUD_INCLUDE_ROOT}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  isocloud_warnings(${target})

  if(ISOCLOUD_INSTALL)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isocloud/${layer}
      FILES_MATCHING PATTERN "*.h" PATTERN "llvm" EXCLUDE)
    install(TARGETS ${target} EXPORT isocloudTargets
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  endif()
endfunction()
