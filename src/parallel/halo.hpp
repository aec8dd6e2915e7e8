#pragma once
// Internal: the ghost particles of one process (copies of other processes' particles near its
// own) and the exchange that refreshes their x, v and T before an evaluation.

#include <mpi.h>

#include <vector>

#include "mesotherm/box.hpp"
#include "mesotherm/state_layout.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// Which particles this process sends to and receives from each other process.
///
/// A particle of rank s is a ghost on rank r when it lies within @p width of the bounding box
/// of r's own particles (folded into the box on periodic axes, minimum image): it then lies
/// within width of every particle r owns that could need it, however the particles are
/// spread, so the plan is exact, not a guess from domain bounds. Ghosts come in the order of
/// their owner's rank, then of the owner's local order: the same plan for the same input.
class Halo {
public:
    /// Plans the halo of this rank's owned particles at @p owned_x (D x n, n >= 1), whose global
    /// ids are @p owned_ids. Collective over @p comm.
    Halo(MPI_Comm comm, const Box& box, const Matrix& owned_x, const std::vector<int>& owned_ids, double width);

    /// Global ids of the ghosts, in their local order (local index owned + k for ghost k).
    const std::vector<int>& ghost_ids() const { return ghost_ids_; }
    /// Number of ghosts.
    int ghosts() const { return static_cast<int>(ghost_ids_.size()); }
    /// Values this rank sends per exchange (particles sent times 2 D + 1), for the statistics.
    std::int64_t values_sent_per_exchange(int dim) const;

    /// Copies @p owned_state (layout @p owned: this rank's particles) into @p local_state (layout
    /// @p local: owned particles first, then ghosts) and fills the ghosts' x, v and T from their
    /// owners. Collective over the communicator (every rank must call it).
    void fill(const StateLayout& owned, const double* owned_state, const StateLayout& local, double* local_state);

private:
    MPI_Comm comm_;
    std::vector<int> send_ranks_;
    std::vector<std::vector<int>> send_particles_;  // owned local indices, per send rank
    std::vector<int> receive_ranks_;
    std::vector<int> receive_counts_;               // particles, per receive rank
    std::vector<int> ghost_ids_;
    std::vector<std::vector<double>> send_buffers_, receive_buffers_;
    std::vector<MPI_Request> requests_;
};

}  // namespace mesotherm
