#pragma once
/// @file parallel/communicator.hpp
/// @brief The MPI communicator a distributed simulation runs on (`mpirun -np P`).

#include <mpi.h>

namespace mesotherm {

/// A handle on an MPI communicator, given to Simulation to run it on every process of it.
/// Not owning: the host keeps MPI initialised (MPI_Init_thread with at least
/// MPI_THREAD_SERIALIZED) and the communicator alive while any simulation uses it. A
/// simulation duplicates it, so its messages never meet the host's.
class Communicator {
public:
    /// Wraps @p comm; throws mesotherm::Error when MPI is not initialised.
    explicit Communicator(MPI_Comm comm);
    /// The MPI communicator.
    MPI_Comm handle() const { return comm_; }
    /// This process's rank in it.
    int rank() const { return rank_; }
    /// Number of processes in it.
    int size() const { return size_; }
    /// True on rank 0, the process that writes files and prints.
    bool is_root() const { return rank_ == 0; }

private:
    MPI_Comm comm_;
    int rank_ = 0;
    int size_ = 1;
};

}  // namespace mesotherm
