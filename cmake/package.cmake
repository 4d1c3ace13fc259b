# The CMake package that lets another project find_package(isocloud) and link
# isocloud::isocloud (every layer) or a single layer such as isocloud::ir.
include(CMakePackageConfigHelpers)

add_library(isocloud_all INTERFACE)
set_target_properties(isocloud_all PROPERTIES EXPORT_NAME isocloud)
target_link_libraries(isocloud_all INTERFACE isocloud_ir isocloud_parser isocloud_codegen isocloud_runtime isocloud_render isocloud_scene)
add_library(isocloud::isocloud ALIAS isocloud_all)
install(TARGETS isocloud_all EXPORT isocloudTargets)

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/isocloud)
install(EXPORT isocloudTargets NAMESPACE isocloud:: DESTINATION ${config_dir})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/isocloudConfig.cmake.in
  ${CMAKE_BINARY_DIR}/isocloudConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/isocloudConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/isocloudConfig.cmake ${CMAKE_BINARY_DIR}/isocloudConfigVersion.cmake
  DESTINATION ${config_dir})
