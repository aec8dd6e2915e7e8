// Sanitized builds only (src/cli/CMakeLists.txt): the CLI may start Open MPI for the AMG
// preconditioner, whose leaks at exit the sanitizers must not count as the CLI's.
#include "linear/open_mpi_leak_hooks.hpp"
