# Every ctest entry has a timeout, so a hung test fails instead of stalling CI (without a
# TIMEOUT property ctest waits 1e7 s). tests/check_test_list.py (ctest
# `ctest_entries_unique_and_timed`) fails when an entry has none.
#
# MESOTHERM_TEST_TIMEOUT: the seconds of every entry that sets no timeout of its own (the
# GoogleTest cases get it at discovery). The slowest Release entries take about a minute, the
# sanitized ones (ASan + UBSan) several times longer, hence 300 s and 600 s.
if(MESOTHERM_SANITIZE OR MESOTHERM_FUZZ)
  set(MESOTHERM_TEST_TIMEOUT 600 CACHE STRING "Timeout (s) of a ctest entry that sets none")
else()
  set(MESOTHERM_TEST_TIMEOUT 300 CACHE STRING "Timeout (s) of a ctest entry that sets none")
endif()

# Gives each test of the calling directory (add_test there) without a TIMEOUT property
# MESOTHERM_TEST_TIMEOUT. Call it at the end of a CMakeLists.txt that adds tests: test
# properties can only be read and set in the directory that added the test.
function(mesotherm_default_test_timeouts)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(test IN LISTS tests)
    get_test_property(${test} TIMEOUT timeout)
    if(NOT timeout)
      set_tests_properties(${test} PROPERTIES TIMEOUT ${MESOTHERM_TEST_TIMEOUT})
    endif()
  endforeach()
endfunction()
