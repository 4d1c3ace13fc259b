add_executable(isocloud main.cpp arguments.cpp command_support.cpp scene_options.cpp eval_command.cpp diff_command.cpp
  print_command.cpp list_command.cpp compile_command.cpp points_request.cpp points_command.cpp mesh_command.cpp render_command.cpp
  repl_command.cpp repl_session.cpp line_reader.cpp derivatives.cpp interruption.cpp intersection_check.cpp
  view_command.cpp view_server.cpp query_words.cpp session_pool.cpp client_requests.cpp web_assets.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/web_asset_bytes.cpp)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBEDIT REQUIRED IMPORTED_TARGET libedit)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# The viewer's page (web/) and the three.js modules it imports (installed by
# scripts/install-deps from web/package-lock.json), built into the program.
set(web ${PROJECT_SOURCE_DIR}/web)
set(three ${web}/node_modules/three)
file(GLOB page_files RELATIVE ${web} ${web}/*.html ${web}/*.css ${web}/js/*.js)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${web} ${web}/js)
set(web_assets
  /lib/three/three.module.js=${three}/build/three.module.js
  /lib/three/three.core.js=${three}/build/three.core.js
  /lib/three/addons/controls/OrbitControls.js=${three}/examples/jsm/controls/OrbitControls.js)
foreach(file IN LISTS page_files)
  list(APPEND web_assets /${file}=${web}/${file})
endforeach()
list(JOIN web_assets "|" joined_assets)
set(web_asset_files ${web_assets})
list(TRANSFORM web_asset_files REPLACE "^[^=]*=" "")
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_asset_bytes.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/web_asset_bytes.cpp "-DASSETS=${joined_assets}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${web_asset_files} ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  COMMENT "Embedding the viewer's page" VERBATIM)
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/web_asset_bytes.cpp PROPERTIES
  OBJECT_DEPENDS "${web_asset_files}" INCLUDE_DIRECTORIES ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isocloud PRIVATE isocloud::scene isocloud::render isocloud::runtime nlohmann_json::nlohmann_json isocloud::codegen isocloud::parser isocloud::ir CLI11::CLI11 PkgConfig::LIBEDIT PkgConfig::HTTPLIB)
target_compile_definitions(isocloud PRIVATE
  ISOCLOUD_VERSION="${PROJECT_VERSION}"
  ISOCLOUD_SOURCE_SURFACES="${PROJECT_SOURCE_DIR}/examples/surfaces")
isocloud_warnings(isocloud)
isocloud_needs_modules(isocloud)
install(TARGETS isocloud RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
