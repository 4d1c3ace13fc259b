add_executable(isocloud-bench main.cpp ir_bench.cpp eval_bench.cpp mvf_bench.cpp)
target_link_libraries(isocloud-bench PRIVATE isocloud::codegen isocloud::parser isocloud::ir CLI11::CLI11)
target_compile_definitions(isocloud-bench PRIVATE ISOCLOUD_SOURCE_SURFACES="${PROJECT_SOURCE_DIR}/examples/surfaces")
isocloud_warnings(isocloud-bench)
