# One GoogleTest executable per tests/test_*.cpp; shared helpers live in tests/support/.
include(GoogleTest)

file(GLOB MESOTHERM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
file(GLOB MESOTHERM_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(mesotherm_test_support STATIC ${MESOTHERM_TEST_SUPPORT})
target_link_libraries(mesotherm_test_support PUBLIC mesotherm GTest::gtest)
target_include_directories(mesotherm_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/src)
# The application validations integrate whole examples for minutes; every term and load they
# use is also exercised by the faster tests above, so the sanitized build leaves them to the Release
# pass (docs/hardening.md lists what that pass leaves out) and keeps CI within its time.
set(MESOTHERM_RELEASE_ONLY_TESTS test_extrusion test_fracture test_friction test_sintering test_stefan_melting
  test_stefan_melting_3d)
foreach(source ${MESOTHERM_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  if((MESOTHERM_SANITIZE OR MESOTHERM_FUZZ) AND name IN_LIST MESOTHERM_RELEASE_ONLY_TESTS)
    continue()
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE mesotherm_test_support GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE MESOTHERM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(MESOTHERM_SANITIZE OR MESOTHERM_FUZZ)
    target_compile_definitions(${name} PRIVATE MESOTHERM_SANITIZED_BUILD=1)  # see GTEST_SKIP uses
  endif()
  if(TARGET mesotherm_cli)
    target_compile_definitions(${name} PRIVATE MESOTHERM_CLI_PATH="$<TARGET_FILE:mesotherm_cli>")
    add_dependencies(${name} mesotherm_cli)
  endif()
  set(environment ${MESOTHERM_TEST_ENVIRONMENT})
  if(name STREQUAL test_threads)
    # It sets its own thread counts. Its teams share CI's two cores with another test: a member
    # spinning at a barrier (libgomp's default) holds the core its descheduled partner needs
    # (Verlet2D and GmresAmgBlocks2D took 6.4 s spinning, 2.5 s passive, at load 7). The wait
    # policy decides how a thread waits, never what it computes. (One variable only: a list
    # would not survive gtest_discover_tests' PROPERTIES as one value.)
    set(environment OMP_WAIT_POLICY=passive)
  endif()
  # NO_PRETTY_VALUES: a parameterised case is named by GoogleTest's own name (Suite/Test/param
  # name or index), without the " # GetParam() = ..." dump, which for a struct parameter prints
  # its bytes, padding and pointers included, so the ctest name changed from build to build.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
    PROPERTIES ENVIRONMENT "${environment}" TIMEOUT ${MESOTHERM_TEST_TIMEOUT})
endforeach()

# StopWatchdogCli.* (test_stop_watchdog.cpp) preloads this into `mesotherm run`: KLU's
# factorisation becomes a call that never returns, the case the stop watchdog is for. Built
# plain (no sanitizer: it is preloaded ahead of everything, libasan included).
add_library(stuck_factorisation MODULE shims/stuck_factorisation.c)
set_target_properties(stuck_factorisation PROPERTIES COMPILE_OPTIONS "" LINK_OPTIONS "" PREFIX "")
target_link_libraries(stuck_factorisation PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(test_stop_watchdog PRIVATE
  MESOTHERM_STUCK_FACTORISATION_SHIM="$<TARGET_FILE:stuck_factorisation>")
add_dependencies(test_stop_watchdog stuck_factorisation)

# The .h5 inputs the READMEs of kept inputs name are in the tree and tracked by git.
add_test(NAME kept_inputs_exist_and_are_tracked
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_kept_inputs.py ${PROJECT_SOURCE_DIR})

# Every ctest entry has a name of its own and a timeout (cmake/MesothermTestTimeouts.cmake).
add_test(NAME ctest_entries_unique_and_timed
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_test_list.py ${CMAKE_CTEST_COMMAND} ${PROJECT_BINARY_DIR})

# Real tools read the output (tests/output/): ParaView's default reader (pvbatch), H5MD 1.1
# conformance (h5py), MDAnalysis. They use Debian's /usr/bin/python3 with the packages
# scripts/install-deps installs.
if(TARGET mesotherm_cli)
  add_test(NAME output.paraview_reads_sidecars
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/output/check_paraview.py
      $<TARGET_FILE:mesotherm_cli> ${CMAKE_CURRENT_BINARY_DIR}/output-paraview)
  # RESOURCE_LOCK: one private Xvfb at a time (two starting together on a loaded machine failed once).
  set_tests_properties(output.paraview_reads_sidecars PROPERTIES TIMEOUT 300 RESOURCE_LOCK xvfb
    ENVIRONMENT "${MESOTHERM_TEST_ENVIRONMENT}")
  add_test(NAME output.h5md_conformance
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/output/check_h5md.py
      $<TARGET_FILE:mesotherm_cli> ${CMAKE_CURRENT_BINARY_DIR}/output-h5md)
  set_tests_properties(output.h5md_conformance PROPERTIES TIMEOUT 300 ENVIRONMENT "${MESOTHERM_TEST_ENVIRONMENT}")
  # The observables as h5py, `mesotherm info` and scripts/plot-observables see them (docs/output.md).
  add_test(NAME output.observables_h5py
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/output/check_observables.py
      $<TARGET_FILE:mesotherm_cli> ${CMAKE_CURRENT_BINARY_DIR}/output-observables)
  set_tests_properties(output.observables_h5py PROPERTIES TIMEOUT 120 ENVIRONMENT "${MESOTHERM_TEST_ENVIRONMENT}")
  if(TARGET mesotherm_python)  # mesotherm.mdanalysis lives in the Python package
    add_test(NAME output.mdanalysis_reads_3d
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/output/check_mdanalysis.py
        $<TARGET_FILE:mesotherm_cli> ${CMAKE_CURRENT_BINARY_DIR}/output-mdanalysis)
    set_tests_properties(output.mdanalysis_reads_3d PROPERTIES TIMEOUT 300
      ENVIRONMENT "${MESOTHERM_TEST_ENVIRONMENT};PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
  endif()
endif()

# MPI (tests/mpi/): the distributed model against the serial one in one program, and the CLI
# under mpirun against the serial CLI, each on 2 and 3 processes (oversubscribed on 2 cores:
# waiting processes yield their core instead of polling).
add_executable(test_distributed_model mpi/test_distributed_model.cpp)
target_link_libraries(test_distributed_model PRIVATE mesotherm_test_support GTest::gtest)
target_compile_definitions(test_distributed_model PRIVATE MESOTHERM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# One model for any process count: host terms under MPI and migration (tests/mpi/test_migration.cpp).
add_executable(test_migration mpi/test_migration.cpp)
target_link_libraries(test_migration PRIVATE mesotherm_test_support GTest::gtest)
target_compile_definitions(test_migration PRIVATE MESOTHERM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set(MESOTHERM_MPIRUN ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)
foreach(processes 2 3)
  add_test(NAME mpi.library_np${processes}
    COMMAND ${MESOTHERM_MPIRUN} -np ${processes} $<TARGET_FILE:test_distributed_model>)
  set_tests_properties(mpi.library_np${processes} PROPERTIES TIMEOUT 600 PROCESSORS 2
    ENVIRONMENT "${MESOTHERM_TEST_ENVIRONMENT};OMPI_MCA_mpi_yield_when_idle=1")
endforeach()
add_test(NAME mpi.migration_np2 COMMAND ${MESOTHERM_MPIRUN} -np 2 $<TARGET_FILE:test_migration>)
set_tests_properties(mpi.migration_np2 PROPERTIES TIMEOUT 600 PROCESSORS 2
  ENVIRONMENT "${MESOTHERM_TEST_ENVIRONMENT};OMPI_MCA_mpi_yield_when_idle=1")
if(TARGET mesotherm_cli)
  foreach(mode np2 np3 restart stop migrate)
    add_test(NAME mpi.cli_${mode}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi/check_cli_runs.py
        $<TARGET_FILE:mesotherm_cli> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/mpi-cli-${mode} ${mode})
    set_tests_properties(mpi.cli_${mode} PROPERTIES TIMEOUT 600 PROCESSORS 2
      ENVIRONMENT "${MESOTHERM_TEST_ENVIRONMENT};OMPI_MCA_mpi_yield_when_idle=1")
  endforeach()
  # Across process counts (tests/mpi/check_process_counts.py, issue 22 item 5): restart P -> Q,
  # the same P twice to the same bits, ParaView and MDAnalysis reading a 2-process run, and a
  # signal stopping every process. Each about 5 to 15 s on 2 idle cores.
  set(mesotherm_process_count_checks
    restart_1to2:restart-1-2 restart_2to1:restart-2-1 restart_3to2:restart-3-2 restart_2to3:restart-2-3
    same_bits_np2:same-bits-np2 same_bits_np3:same-bits-np3
    signal_term_mpirun:signal-term-mpirun signal_int_mpirun:signal-int-mpirun signal_term_ranks:signal-term-ranks)
  set(mesotherm_process_count_environment "${MESOTHERM_TEST_ENVIRONMENT};OMPI_MCA_mpi_yield_when_idle=1")
  if(TARGET mesotherm_python)  # MDAnalysis reads through mesotherm.mdanalysis
    list(APPEND mesotherm_process_count_checks readers_np2:readers-np2)
    list(APPEND mesotherm_process_count_environment "PYTHONPATH=${PROJECT_BINARY_DIR}/python" PYTHONDONTWRITEBYTECODE=1)
  endif()
  foreach(check ${mesotherm_process_count_checks})
    string(REPLACE ":" ";" check "${check}")
    list(GET check 0 name)
    list(GET check 1 mode)
    add_test(NAME mpi.${name}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi/check_process_counts.py
        $<TARGET_FILE:mesotherm_cli> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/mpi-${mode} ${mode})
    set_tests_properties(mpi.${name} PROPERTIES TIMEOUT 300 PROCESSORS 2
      ENVIRONMENT "${mesotherm_process_count_environment}")
  endforeach()
  if(TEST mpi.readers_np2)
    set_tests_properties(mpi.readers_np2 PROPERTIES RESOURCE_LOCK xvfb)  # see output.paraview_reads_sidecars
  endif()
endif()

mesotherm_default_test_timeouts()
