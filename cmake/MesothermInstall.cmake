# Install rules and the CMake package: headers under include/mesotherm, the library, and
# lib/cmake/mesotherm/{mesothermConfig, mesothermConfigVersion, mesothermTargets}.cmake,
# so that a host writes find_package(mesotherm) and links mesotherm::mesotherm.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(MESOTHERM_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mesotherm)
set(MESOTHERM_EIGEN_VERSION 3.4)
set(MESOTHERM_SUNDIALS_VERSION 6.4)
get_target_property(_mesotherm_type mesotherm TYPE)
if(_mesotherm_type STREQUAL "STATIC_LIBRARY")
  set(MESOTHERM_LIBRARY_KIND "a static library")
else()
  set(MESOTHERM_LIBRARY_KIND "a shared library")
endif()

install(TARGETS mesotherm EXPORT mesothermTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/mesotherm
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(EXPORT mesothermTargets
  NAMESPACE mesotherm::
  DESTINATION ${MESOTHERM_PACKAGE_DIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/mesothermConfig.cmake.in
  ${PROJECT_BINARY_DIR}/package/mesothermConfig.cmake
  INSTALL_DESTINATION ${MESOTHERM_PACKAGE_DIR})
# 0.x: a minor release may change the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/mesothermConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/package/mesothermConfig.cmake
  ${PROJECT_BINARY_DIR}/package/mesothermConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/FindHYPRE.cmake
  DESTINATION ${MESOTHERM_PACKAGE_DIR})
install(FILES ${PROJECT_SOURCE_DIR}/docs/library.md
  DESTINATION ${CMAKE_INSTALL_DOCDIR})
