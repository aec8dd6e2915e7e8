# `cmake --install` puts the Python package into <prefix>/${SITE}, and Python imports it
# from there (not from the build tree). Run by CTest as python_install.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
  RESULT_VARIABLE status OUTPUT_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${status})")
endif()
set(site ${WORK_DIR}/prefix/${SITE})
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} PYTHONDONTWRITEBYTECODE=1 ${PYTHON} -c
    "import mesotherm, sys; assert mesotherm.__file__.startswith(sys.argv[1]), mesotherm.__file__; s = mesotherm.System.from_lattice('hex', cells=(3, 2)); print(mesotherm.__file__, len(s))"
    ${site}
  RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE errors)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "importing the installed package failed: ${errors}")
endif()
message(STATUS "installed package: ${output}")
file(REMOVE_RECURSE ${WORK_DIR})
