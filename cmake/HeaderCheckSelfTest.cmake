# Shows that the header check can fail: builds the fixture in header-check-selftest/ and
# requires the good header's check to pass and the one missing an include to fail, naming it.
#
#   cmake -DWORK_DIR=<scratch dir> -DCXX=<compiler> -P HeaderCheckSelfTest.cmake
if(NOT WORK_DIR OR NOT CXX)
  message(FATAL_ERROR "usage: cmake -DWORK_DIR=<dir> -DCXX=<compiler> -P ${CMAKE_CURRENT_LIST_FILE}")
endif()
file(REMOVE_RECURSE ${WORK_DIR})

function(run_step expect_success)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(expect_success AND NOT rc EQUAL 0)
    message(FATAL_ERROR "expected success: ${ARGN}\n${out}")
  elseif(NOT expect_success AND rc EQUAL 0)
    message(FATAL_ERROR "expected failure, but it succeeded: ${ARGN}\n${out}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

run_step(TRUE ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR}/header-check-selftest -B ${WORK_DIR}
  -DCMAKE_CXX_COMPILER=${CXX})
run_step(TRUE ${CMAKE_COMMAND} --build ${WORK_DIR} --target good_headers)
run_step(FALSE ${CMAKE_COMMAND} --build ${WORK_DIR} --target broken_headers)
if(NOT step_output MATCHES "missing_include\\.hpp")
  message(FATAL_ERROR "the failing header check does not name missing_include.hpp:\n${step_output}")
endif()
message(STATUS "header check: passes a self-contained header, rejects one missing an include")
file(REMOVE_RECURSE ${WORK_DIR})
