# libFuzzer targets (MESOTHERM_FUZZ=ON, clang): run them with scripts/fuzz.
foreach(target fuzz_case_file fuzz_h5md_reader)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE mesotherm)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The H5MD target checks that no HDF5 identifier outlives the reader.
target_link_libraries(fuzz_h5md_reader PRIVATE HDF5::HDF5)
