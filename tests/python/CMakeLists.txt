# The pytest suite of the Python module: one CTest test per tests/python/test_*.py (so
# `ctest -j` runs them side by side), the example examples/python/melting.py, the module
# under mpirun (mpi_simulation.py) and an install check (the package imports from a
# `cmake --install` prefix).
file(GLOB MESOTHERM_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
set(MESOTHERM_PYTHON_TEST_ENVIRONMENT
  PYTHONPATH=${PROJECT_BINARY_DIR}/python
  PYTHONDONTWRITEBYTECODE=1
  ${MESOTHERM_TEST_ENVIRONMENT}
  MPLBACKEND=Agg
  MESOTHERM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  MESOTHERM_CLI=$<$<TARGET_EXISTS:mesotherm_cli>:$<TARGET_FILE:mesotherm_cli>>)
foreach(test_file ${MESOTHERM_PYTHON_TESTS})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME python_${name}
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${MESOTHERM_PYTHON_TEST_ENVIRONMENT}")
endforeach()

add_test(NAME python_example_melting
  COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/melting.py
          --output-dir ${CMAKE_CURRENT_BINARY_DIR}/example-melting
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python_example_melting PROPERTIES ENVIRONMENT "${MESOTHERM_PYTHON_TEST_ENVIRONMENT}")

# Python under MPI: Simulation and run_case on an mpi4py communicator of 2 processes against
# serial runs (oversubscribed on 2 cores, as tests/CMakeLists.txt's mpi.* entries are).
if(MESOTHERM_MPI4PY_INCLUDE_DIR)
  add_test(NAME python_mpi_np2
    COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -np 2 ${Python_EXECUTABLE}
            ${CMAKE_CURRENT_SOURCE_DIR}/mpi_simulation.py ${CMAKE_CURRENT_BINARY_DIR}/mpi-np2
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_mpi_np2 PROPERTIES TIMEOUT 600 PROCESSORS 2
    ENVIRONMENT "${MESOTHERM_PYTHON_TEST_ENVIRONMENT};OMPI_MCA_mpi_yield_when_idle=1")
endif()

add_test(NAME python_install
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPYTHON=${Python_EXECUTABLE}
          -DSITE=${MESOTHERM_PYTHON_INSTALL_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/InstallCheck.cmake)

mesotherm_default_test_timeouts()
