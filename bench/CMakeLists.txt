# Google Benchmark programs (built only with -DMESOTHERM_BUILD_BENCH=ON, never run by ctest).
# Every bench/bench_*.cpp becomes one executable; scripts/bench builds and runs them.
file(GLOB MESOTHERM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${MESOTHERM_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE mesotherm benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE MESOTHERM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
# Writes the LAMMPS tables and data file of the benchmark crystal (no Google Benchmark).
add_executable(lammps_bench_files ${CMAKE_CURRENT_SOURCE_DIR}/lammps_bench_files.cpp)
target_link_libraries(lammps_bench_files PRIVATE mesotherm)
target_compile_options(lammps_bench_files PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(lammps_bench_files PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
