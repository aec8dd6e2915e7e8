cmake_minimum_required(VERSION 3.19)  # 3.19: FindHDF5 defines HDF5::HDF5
project(mesotherm VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Built inside another project (add_subdirectory, FetchContent), mesotherm builds only the library.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MESOTHERM_IS_TOP_LEVEL ON)
else()
  set(MESOTHERM_IS_TOP_LEVEL OFF)
endif()
option(MESOTHERM_BUILD_TESTS "Build the GoogleTest suite" ${MESOTHERM_IS_TOP_LEVEL})
option(MESOTHERM_BUILD_BENCH "Build the Google Benchmark programs in bench/" OFF)
option(MESOTHERM_BUILD_CLI "Build the mesotherm command-line program" ${MESOTHERM_IS_TOP_LEVEL})
option(MESOTHERM_INSTALL "Generate the install rules and the CMake package" ${MESOTHERM_IS_TOP_LEVEL})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED CONFIG)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(toml11 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
# Threads: owner-computes loops over particles (GCC's libgomp); OMP_NUM_THREADS sets the count.
find_package(OpenMP REQUIRED COMPONENTS CXX)

add_subdirectory(src)
if(MESOTHERM_INSTALL)
  include(cmake/MesothermInstall.cmake)
endif()
if(MESOTHERM_IS_TOP_LEVEL)
  include(cmake/MesothermDocs.cmake)
endif()
if(MESOTHERM_BUILD_CLI)
  find_package(CLI11 REQUIRED CONFIG)
  add_subdirectory(src/cli)
endif()
if(MESOTHERM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED CONFIG)
  add_subdirectory(tests)
  include(cmake/MesothermHeaderCheck.cmake)
  # Every public header compiles on its own, seeing only what a consumer sees (Eigen).
  mesotherm_add_header_check(mesotherm_headers_standalone
    INCLUDE_DIR ${PROJECT_SOURCE_DIR}/include LINK Eigen3::Eigen)
  add_test(NAME headers_standalone
    COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target mesotherm_headers_standalone)
  add_test(NAME header_check_rejects_missing_include
    COMMAND ${CMAKE_COMMAND} -DWORK_DIR=${PROJECT_BINARY_DIR}/header-check-selftest
            -DCXX=${CMAKE_CXX_COMPILER} -P ${PROJECT_SOURCE_DIR}/cmake/HeaderCheckSelfTest.cmake)
endif()
if(MESOTHERM_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
  add_subdirectory(bench)
endif()
