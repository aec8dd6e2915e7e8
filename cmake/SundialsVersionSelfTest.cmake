# Shows that configure refuses a SUNDIALS outside the supported range with a clear message:
# configures a one-line project that includes MesothermFindSundials.cmake against fake
# SUNDIALS packages 7.1.0 and 6.1.0 (which must fail, naming the version and the range) and
# against the installed one (which must pass).
#
#   cmake -DWORK_DIR=<scratch dir> -P SundialsVersionSelfTest.cmake
if(NOT WORK_DIR)
  message(FATAL_ERROR "usage: cmake -DWORK_DIR=<dir> -P ${CMAKE_CURRENT_LIST_FILE}")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
file(WRITE ${WORK_DIR}/project/CMakeLists.txt
  "cmake_minimum_required(VERSION 3.19)\nproject(sundials_range LANGUAGES C)\n"
  "include(${CMAKE_CURRENT_LIST_DIR}/MesothermFindSundials.cmake)\n")

function(configure_against version expect_success)
  set(args -S ${WORK_DIR}/project -B ${WORK_DIR}/build-${version})
  if(NOT version STREQUAL "installed")
    set(fake ${WORK_DIR}/sundials-${version})
    file(WRITE ${fake}/SUNDIALSConfig.cmake "set(SUNDIALS_VERSION ${version})\n")
    file(WRITE ${fake}/SUNDIALSConfigVersion.cmake
      "set(PACKAGE_VERSION ${version})\nset(PACKAGE_VERSION_COMPATIBLE TRUE)\n")
    list(APPEND args -DSUNDIALS_DIR=${fake})
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(expect_success AND NOT rc EQUAL 0)
    message(FATAL_ERROR "SUNDIALS ${version}: configure should pass:\n${out}")
  elseif(NOT expect_success)
    if(rc EQUAL 0)
      message(FATAL_ERROR "SUNDIALS ${version}: configure passed, but the version is outside the range:\n${out}")
    endif()
    string(REGEX REPLACE "[ \n]+" " " flat "${out}")
    if(NOT flat MATCHES "needs SUNDIALS >= 6.4 and < 7.0, but found SUNDIALS ${version}")
      message(FATAL_ERROR "SUNDIALS ${version}: the message does not name the version and the range:\n${out}")
    endif()
  endif()
endfunction()

configure_against(7.1.0 FALSE)
configure_against(6.1.0 FALSE)
configure_against(installed TRUE)
message(STATUS "SUNDIALS range: 7.1.0 and 6.1.0 refused with a clear message, the installed one accepted")
file(REMOVE_RECURSE ${WORK_DIR})
