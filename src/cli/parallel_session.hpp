#pragma once
// MPI for `mpirun -np P mesotherm ...`: the program initialises MPI when it was started as one
// of several processes, runs `run` and `restart` on MPI_COMM_WORLD, and finalises it at exit.

#include <memory>

#include "mesotherm/parallel/communicator.hpp"

namespace mesotherm::cli {

/// The processes this program was started with.
class ParallelSession {
public:
    /// Initialises MPI when a launcher (mpirun, srun) started more than one process; else
    /// does nothing and the program runs serially, MPI started only if a solver needs it.
    ParallelSession();
    /// Finalises MPI if this session initialised it.
    ~ParallelSession();
    ParallelSession(const ParallelSession&) = delete;
    ParallelSession& operator=(const ParallelSession&) = delete;

    /// MPI_COMM_WORLD when started as several processes, else null.
    const Communicator* world() const { return world_.get(); }
    /// True on the process that prints (rank 0, or the only one).
    bool is_root() const { return !world_ || world_->is_root(); }

private:
    std::unique_ptr<Communicator> world_;
};

/// The session of the running program (set by main() for the commands).
const ParallelSession& parallel_session();
/// True when this process prints (no session set, serial, or rank 0).
bool this_process_prints();
/// Installs @p session as the running program's (main() does, once).
void set_parallel_session(const ParallelSession* session);

}  // namespace mesotherm::cli
