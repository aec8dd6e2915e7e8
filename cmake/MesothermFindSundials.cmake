# SUNDIALS: the back ends in src/integrators/sundials use the 6.x API (SUNContext without
# SUNLogger/SUNErrCode, realtype, CVodeSetErrHandlerFn). 7.0 removed parts of it, so a
# SUNDIALS outside [MESOTHERM_SUNDIALS_MIN, MESOTHERM_SUNDIALS_BELOW) is refused here with a
# clear message instead of failing later in the compiler.
set(MESOTHERM_SUNDIALS_MIN 6.4)
set(MESOTHERM_SUNDIALS_BELOW 7.0)
find_package(SUNDIALS CONFIG)
if(NOT SUNDIALS_FOUND)
  message(FATAL_ERROR "mesotherm needs SUNDIALS >= ${MESOTHERM_SUNDIALS_MIN} and < ${MESOTHERM_SUNDIALS_BELOW} "
                      "(Debian 12: libsundials-dev); none was found. Set SUNDIALS_DIR to its CMake directory.")
endif()
if(SUNDIALS_VERSION VERSION_LESS MESOTHERM_SUNDIALS_MIN OR
   NOT SUNDIALS_VERSION VERSION_LESS MESOTHERM_SUNDIALS_BELOW)
  message(FATAL_ERROR "mesotherm needs SUNDIALS >= ${MESOTHERM_SUNDIALS_MIN} and < ${MESOTHERM_SUNDIALS_BELOW}, "
                      "but found SUNDIALS ${SUNDIALS_VERSION} in ${SUNDIALS_DIR}. "
                      "Point SUNDIALS_DIR at a supported SUNDIALS installation.")
endif()
message(STATUS "mesotherm: SUNDIALS ${SUNDIALS_VERSION} (supported: >= ${MESOTHERM_SUNDIALS_MIN}, < ${MESOTHERM_SUNDIALS_BELOW})")
