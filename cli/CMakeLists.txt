add_executable(isocloud main.cpp arguments.cpp command_support.cpp scene_options.cpp eval_command.cpp diff_command.cpp
  print_command.cpp list_command.cpp compile_command.cpp points_command.cpp render_command.cpp
  repl_command.cpp repl_session.cpp line_reader.cpp derivatives.cpp interruption.cpp intersection_check.cpp)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBEDIT REQUIRED IMPORTED_TARGET libedit)
target_link_libraries(isocloud PRIVATE isocloud::scene isocloud::render isocloud::runtime nlohmann_json::nlohmann_json isocloud::codegen isocloud::parser isocloud::ir CLI11::CLI11 PkgConfig::LIBEDIT)
target_compile_definitions(isocloud PRIVATE
  ISOCLOUD_VERSION="${PROJECT_VERSION}"
  ISOCLOUD_SOURCE_SURFACES="${PROJECT_SOURCE_DIR}/examples/surfaces")
isocloud_warnings(isocloud)
install(TARGETS isocloud RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
