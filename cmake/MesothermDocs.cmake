# Target `docs`: the API reference from the /// comments of include/mesotherm, by Doxygen,
# into <build>/docs/html. Without Doxygen the target fails with a message saying so.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(MESOTHERM_DOCS_OUTPUT ${PROJECT_BINARY_DIR}/docs)
  configure_file(${PROJECT_SOURCE_DIR}/docs/Doxyfile.in ${MESOTHERM_DOCS_OUTPUT}/Doxyfile @ONLY)
  add_custom_target(docs
    COMMAND Doxygen::doxygen ${MESOTHERM_DOCS_OUTPUT}/Doxyfile
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "Doxygen: API reference in ${MESOTHERM_DOCS_OUTPUT}/html/index.html, warnings in warnings.log"
    VERBATIM)
else()
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E echo
      "docs: doxygen was not found; install it (Debian: apt-get install doxygen) and re-run cmake"
    COMMAND ${CMAKE_COMMAND} -E false
    VERBATIM)
endif()
