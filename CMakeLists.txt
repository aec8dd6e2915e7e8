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
# The Python module (python/) needs pybind11; it is built for Debian's python3 by default.
if(MESOTHERM_IS_TOP_LEVEL)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the mesotherm module")
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
option(MESOTHERM_PYTHON "Build the mesotherm Python module (needs pybind11)" ${pybind11_FOUND})
option(MESOTHERM_BUILD_CHECKS "Test the build itself: headers compile alone, the SUNDIALS range check (compile-time only; off in the sanitizer tree)" ON)
option(MESOTHERM_SANITIZE "Build library, CLI and tests with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MESOTHERM_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies the sanitizers)" OFF)
if(MESOTHERM_SANITIZE OR MESOTHERM_FUZZ)
  include(cmake/MesothermSanitize.cmake)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(cmake/MesothermFindSundials.cmake)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(toml11 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
# Threads: owner-computes loops over particles (GCC's libgomp); OMP_NUM_THREADS sets the count.
find_package(OpenMP REQUIRED COMPONENTS CXX)
# The AMG block preconditioner (src/linear): hypre's BoomerAMG, which Debian builds with MPI.
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(HYPRE REQUIRED)
find_package(MPI REQUIRED COMPONENTS C)
# std::thread: the run's stop watchdog (src/stop_watchdog.hpp).
find_package(Threads REQUIRED)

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
if(MESOTHERM_PYTHON)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  add_subdirectory(python)
endif()
if(MESOTHERM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED CONFIG)
  # ctest -j2 runs two tests at once on CI's two cores, so each test gets one OpenMP thread; the
  # thread tests (tests/test_threads.cpp) set their own counts.
  set(MESOTHERM_TEST_ENVIRONMENT OMP_NUM_THREADS=1)
  add_subdirectory(tests)
  if(MESOTHERM_PYTHON)
    add_subdirectory(tests/python)
  endif()
  if(MESOTHERM_BUILD_CHECKS)
    include(cmake/MesothermHeaderCheck.cmake)
    # Every public header compiles on its own, seeing only what a consumer sees (Eigen, MPI's C API).
    mesotherm_add_header_check(mesotherm_headers_standalone
      INCLUDE_DIR ${PROJECT_SOURCE_DIR}/include LINK Eigen3::Eigen MPI::MPI_C)
    add_test(NAME headers_standalone
      COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target mesotherm_headers_standalone)
    add_test(NAME sundials_outside_supported_range_is_refused
      COMMAND ${CMAKE_COMMAND} -DWORK_DIR=${PROJECT_BINARY_DIR}/sundials-range-selftest
              -P ${PROJECT_SOURCE_DIR}/cmake/SundialsVersionSelfTest.cmake)
    add_test(NAME header_check_rejects_missing_include
      COMMAND ${CMAKE_COMMAND} -DWORK_DIR=${PROJECT_BINARY_DIR}/header-check-selftest
              -DCXX=${CMAKE_CXX_COMPILER} -P ${PROJECT_SOURCE_DIR}/cmake/HeaderCheckSelfTest.cmake)
  endif()
endif()
if(MESOTHERM_FUZZ)
  add_subdirectory(fuzz)
endif()
if(MESOTHERM_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
  add_subdirectory(bench)
endif()
