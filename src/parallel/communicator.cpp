#include "mesotherm/parallel/communicator.hpp"

#include "mesotherm/error.hpp"

namespace mesotherm {

Communicator::Communicator(MPI_Comm comm) : comm_(comm) {
    int initialized = 0, finalized = 0;
    MPI_Initialized(&initialized);
    MPI_Finalized(&finalized);
    require(initialized != 0 && finalized == 0,
            "Communicator: MPI is not running (call MPI_Init_thread before, MPI_Finalize after the simulation)");
    require(comm != MPI_COMM_NULL, "Communicator: MPI_COMM_NULL");
    MPI_Comm_rank(comm, &rank_);
    MPI_Comm_size(comm, &size_);
}

}  // namespace mesotherm
