#include "parallel_session.hpp"

#include <cstdlib>
#include <cstring>

#include "mesotherm/error.hpp"

namespace mesotherm::cli {
namespace {

/// Process count announced by the launcher in the environment (Open MPI, PMI, Slurm), or 1.
int launched_processes() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
        const char* value = std::getenv(name);
        if (value != nullptr && *value != '\0') return std::atoi(value);
    }
    return 1;
}

const ParallelSession* running_session = nullptr;

}  // namespace

ParallelSession::ParallelSession() {
    if (launched_processes() <= 1) return;
    int provided = 0;
    require(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided) == MPI_SUCCESS,
            "mpirun started this program, but MPI_Init_thread failed");
    require(provided >= MPI_THREAD_SERIALIZED,
            "this MPI library does not provide MPI_THREAD_SERIALIZED, which mesotherm needs");
    world_ = std::make_unique<Communicator>(MPI_COMM_WORLD);
}

ParallelSession::~ParallelSession() {
    if (!world_) return;
    world_.reset();
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
}

const ParallelSession& parallel_session() {
    require_invariant(running_session != nullptr, "the program's parallel session is not set");
    return *running_session;
}

bool this_process_prints() { return running_session == nullptr || running_session->is_root(); }

void set_parallel_session(const ParallelSession* session) { running_session = session; }

}  // namespace mesotherm::cli
