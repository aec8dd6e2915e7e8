# MESOTHERM_SANITIZE=ON: everything built here (library, CLI, tests) gets AddressSanitizer
# (leak checks included) and UndefinedBehaviorSanitizer. Undefined behaviour aborts instead
# of printing and carrying on, so a test that triggers it fails. MESOTHERM_FUZZ=ON adds the
# libFuzzer coverage instrumentation (clang only); the targets in fuzz/ link the fuzzer.
set(MESOTHERM_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
if(MESOTHERM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MESOTHERM_FUZZ needs clang (libFuzzer): configure with CXX=clang++ CC=clang")
  endif()
  list(APPEND MESOTHERM_SANITIZER_FLAGS -fsanitize=fuzzer-no-link)
endif()
add_compile_options(${MESOTHERM_SANITIZER_FLAGS})
add_link_options(-fsanitize=address,undefined)
message(STATUS "mesotherm: building with ${MESOTHERM_SANITIZER_FLAGS}")
