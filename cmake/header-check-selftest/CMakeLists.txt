# Fixture of the header-check self-test (cmake/HeaderCheckSelfTest.cmake): one header that
# compiles alone and one that misses an include, each checked by its own target.
cmake_minimum_required(VERSION 3.19)
project(header_check_selftest LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../MesothermHeaderCheck.cmake)

file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/good ${CMAKE_CURRENT_BINARY_DIR}/broken)
file(COPY include/fixture/good.hpp DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/good/fixture)
file(COPY include/fixture/good.hpp include/fixture/missing_include.hpp
  DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/broken/fixture)
mesotherm_add_header_check(good_headers INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/good)
mesotherm_add_header_check(broken_headers INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/broken)
