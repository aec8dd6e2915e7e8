# libFuzzer targets (MESOTHERM_FUZZ=ON, clang): run them with scripts/fuzz.
foreach(target fuzz_case_file fuzz_h5md_reader)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE mesotherm)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The case-file target calls the reader's private guards (src/io) before its own TOML pre-scan.
target_include_directories(fuzz_case_file PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fuzz_case_file PRIVATE toml11::toml11)
# The H5MD target checks that no HDF5 identifier outlives the reader.
target_link_libraries(fuzz_h5md_reader PRIVATE HDF5::HDF5)
