# The `mesotherm` Python package: the pybind11 extension mesotherm/_core plus __init__.py and
# the pure-Python mdanalysis.py, laid out in <build>/python/ so that PYTHONPATH=<build>/python
# finds it, and installed into the prefix's site-packages (MESOTHERM_PYTHON_INSTALL_DIR).
pybind11_add_module(mesotherm_python MODULE NO_EXTRAS
  src/module.cpp src/convert.cpp src/names.cpp src/bind_system.cpp src/bind_options.cpp
  src/bind_model.cpp src/bind_simulation.cpp src/bind_case.cpp src/bind_h5md.cpp src/communicator.cpp)
target_link_libraries(mesotherm_python PRIVATE mesotherm)
target_compile_options(mesotherm_python PRIVATE -Wall -Wextra)

# comm= (a run on the processes of an mpi4py communicator) takes the MPI_Comm through mpi4py's
# C API, whose header comes with mpi4py (Debian: python3-mpi4py). mpi4py is needed at run time
# only when comm= is given; built without the header, comm= raises ImportError saying so.
if(NOT DEFINED MESOTHERM_MPI4PY_INCLUDE_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import mpi4py; print(mpi4py.get_include())"
    OUTPUT_VARIABLE _mesotherm_mpi4py OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
    RESULT_VARIABLE _mesotherm_mpi4py_status)
  if(NOT _mesotherm_mpi4py_status EQUAL 0 OR NOT EXISTS "${_mesotherm_mpi4py}/mpi4py/mpi4py.h")
    set(_mesotherm_mpi4py "")
  endif()
  set(MESOTHERM_MPI4PY_INCLUDE_DIR "${_mesotherm_mpi4py}" CACHE PATH
    "mpi4py's C header directory (mpi4py.get_include()); empty: the Python module has no comm=")
endif()
if(MESOTHERM_MPI4PY_INCLUDE_DIR)
  target_include_directories(mesotherm_python SYSTEM PRIVATE ${MESOTHERM_MPI4PY_INCLUDE_DIR})
  target_compile_definitions(mesotherm_python PRIVATE MESOTHERM_PYTHON_MPI4PY=1)
else()
  message(STATUS "mpi4py's header not found: the Python module is built without comm=")
endif()
set(MESOTHERM_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/mesotherm)
set_target_properties(mesotherm_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${MESOTHERM_PYTHON_PACKAGE_DIR})
configure_file(mesotherm/__init__.py ${MESOTHERM_PYTHON_PACKAGE_DIR}/__init__.py COPYONLY)
configure_file(mesotherm/mdanalysis.py ${MESOTHERM_PYTHON_PACKAGE_DIR}/mdanalysis.py COPYONLY)

# Relative to the install prefix: Debian's python3 searches <prefix>/lib/python3.X/dist-packages
# for /usr/local (its "posix_local" scheme), others <prefix>/lib/python3.X/site-packages.
if(NOT DEFINED MESOTHERM_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c
      "import sysconfig; p = sysconfig.get_path('platlib', vars={'base': '@', 'platbase': '@'})[2:]; print(p[len('local/'):] if p.startswith('local/') else p)"
    OUTPUT_VARIABLE _mesotherm_site OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _mesotherm_site_status)
  if(NOT _mesotherm_site_status EQUAL 0 OR _mesotherm_site STREQUAL "")
    set(_mesotherm_site lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
  endif()
  set(MESOTHERM_PYTHON_INSTALL_DIR ${_mesotherm_site} CACHE STRING
    "Where `cmake --install` puts the mesotherm Python package, relative to the prefix")
endif()
install(TARGETS mesotherm_python LIBRARY DESTINATION ${MESOTHERM_PYTHON_INSTALL_DIR}/mesotherm OPTIONAL)
install(FILES mesotherm/__init__.py mesotherm/mdanalysis.py DESTINATION ${MESOTHERM_PYTHON_INSTALL_DIR}/mesotherm)
