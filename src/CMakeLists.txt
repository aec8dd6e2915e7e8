# One .cpp per public header; the CLI lives in src/cli and is built separately.
file(GLOB_RECURSE MESOTHERM_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER MESOTHERM_SOURCES EXCLUDE REGEX ".*/src/cli/.*")

add_library(mesotherm ${MESOTHERM_SOURCES})
add_library(mesotherm::mesotherm ALIAS mesotherm)
target_include_directories(mesotherm PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_include_directories(mesotherm PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(mesotherm
  PUBLIC Eigen3::Eigen MPI::MPI_C
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::arkode_shared
          SUNDIALS::nvecserial_shared SUNDIALS::nvecparallel_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsoldense_shared
          SUNDIALS::sunlinsolklu_shared SUNDIALS::sunlinsolspgmr_shared
          SUNDIALS::sunnonlinsolnewton_shared
          HDF5::HDF5 toml11::toml11 fmt::fmt OpenMP::OpenMP_CXX Threads::Threads
          HYPRE::HYPRE)
target_compile_options(mesotherm PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(mesotherm PRIVATE MESOTHERM_VERSION="${PROJECT_VERSION}")
# The C API of MPI only: no C++ bindings (their library is not linked). Public: the API takes
# an MPI communicator (include/mesotherm/parallel/communicator.hpp).
target_compile_definitions(mesotherm PUBLIC OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
