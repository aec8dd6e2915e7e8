#pragma once
// Include in exactly one source of an executable that may run the AMG preconditioner, which
// starts Open MPI (for hypre): the test programs that reach it, and the CLI in sanitized builds
// (src/cli/sanitize/; the CLI tests run it as a child process). Under the sanitizers Open MPI
// leaks at MPI_Finalize inside its plugins; kept loaded (no dlclose) and unwound slowly, those
// stacks name Open MPI's libraries, and only they are suppressed, so a leak in mesotherm's code
// still fails. Without the sanitizers the hooks are never called.
#include <cstdlib>

extern "C" const char* __asan_default_options() { return "fast_unwind_on_malloc=0"; }
extern "C" const char* __lsan_default_suppressions() {
    return "leak:libopen-pal.so\nleak:libopen-rte.so\nleak:libmpi.so\nleak:libpmix.so\nleak:libhwloc.so\n"
           "leak:libevent\nleak:/openmpi/lib/openmpi3/\nleak:/openmpi/lib/pmix/\n";
}

namespace {
[[maybe_unused]] const bool open_mpi_keeps_its_plugins = [] {
    setenv("OMPI_MCA_mca_base_component_disable_dlclose", "1", 0);
    setenv("PMIX_MCA_mca_base_component_disable_dlclose", "1", 0);
    return true;
}();
}  // namespace
