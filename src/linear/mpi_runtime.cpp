#include "linear/mpi_runtime.hpp"

#include <mpi.h>
#include <HYPRE_utilities.h>

#include <cstdlib>
#include <mutex>

#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

void finalize_mpi_we_started() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (finalized) return;
    HYPRE_Finalize();
    MPI_Finalize();
}

void start() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    require(!finalized, "the AMG preconditioner needs MPI, which the host has already finalised");
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
        int provided = 0;
        require(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided) == MPI_SUCCESS,
                "the AMG preconditioner could not initialise MPI");
        std::atexit(finalize_mpi_we_started);
    }
    HYPRE_Init();
}

}  // namespace

void require_mpi_and_hypre() {
    static std::once_flag started;  // MPI is one per process: the one static of the library
    std::call_once(started, start);
}

std::unique_lock<std::mutex> lock_hypre() {
    static std::mutex hypre;
    return std::unique_lock<std::mutex>(hypre);
}

}  // namespace mesotherm
