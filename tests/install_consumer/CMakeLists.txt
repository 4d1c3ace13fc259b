# A project outside isocloud that finds the installed package, as another
# tool would. Built and run by tests/install_test.cpp.
cmake_minimum_required(VERSION 3.25)
project(isocloud_consumer LANGUAGES CXX)
find_package(isocloud 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE isocloud::isocloud)
