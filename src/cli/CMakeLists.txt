file(GLOB MESOTHERM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT MESOTHERM_CLI_SOURCES)
  message(WARNING "src/cli has no sources yet: the mesotherm program is not built")
  return()
endif()
add_executable(mesotherm_cli ${MESOTHERM_CLI_SOURCES})
if(MESOTHERM_SANITIZE OR MESOTHERM_FUZZ)
  # Open MPI's own leaks at exit, when a run uses AMG (see src/linear/open_mpi_leak_hooks.hpp).
  target_sources(mesotherm_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/open_mpi_leak_hooks.cpp)
  target_include_directories(mesotherm_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
endif()
set_target_properties(mesotherm_cli PROPERTIES OUTPUT_NAME mesotherm
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(mesotherm_cli PRIVATE mesotherm CLI11::CLI11 fmt::fmt toml11::toml11)
target_compile_options(mesotherm_cli PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(mesotherm_cli PRIVATE MESOTHERM_VERSION="${PROJECT_VERSION}"
  MESOTHERM_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
