#pragma once
/// @file block_solver.hpp
/// @brief Private: approximate or exact solves with one diagonal block of the preconditioner
///        (I - gamma J_vv or I - gamma J_TT), behind one interface so the model does not know
///        which linear-algebra library does it.

#include <mpi.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "mesotherm/model_options.hpp"
#include "mesotherm/sparse.hpp"

namespace mesotherm {

/// Solves B z = r for the block B given last to factor().
class BlockSolverBackend {
public:
    virtual ~BlockSolverBackend() = default;
    /// Prepares solves with @p block (square, every row holding its diagonal). @p unknowns_per_node
    /// is how many interleaved unknowns belong to one particle (D for velocities, 1 for
    /// temperatures). Throws mesotherm::Error when the block cannot be used.
    virtual void factor(const CsrMatrix& block, int unknowns_per_node) = 0;
    /// z = B^-1 r (exact for LU, approximate for AMG); r and z hold block.rows values.
    virtual void solve(const double* r, double* z) = 0;
};

/// Sparse LU (Eigen::SparseLU): exact, cost and memory grow faster than N.
std::unique_ptr<BlockSolverBackend> make_sparse_lu_block_solver();
/// @p cycles BoomerAMG V-cycles (hypre) per solve: approximate, cost linear in N. Initialises MPI
/// (single process) when the host has not (see mpi_runtime.hpp).
std::unique_ptr<BlockSolverBackend> make_amg_block_solver(int cycles);

/// The same, on the processes of @p comm: each process factors its rows first_row ..
/// first_row + block.rows - 1 of one matrix (block.col_index in the global numbering), and
/// solve() takes and returns those rows. factor() and solve() are collective over @p comm.
std::unique_ptr<BlockSolverBackend> make_distributed_amg_block_solver(MPI_Comm comm, std::int64_t first_row,
                                                                     int cycles);

/// z = B^-1 r for a velocity vector (D interleaved components per particle) and a scalar block B
/// shared by the components: D solves with @p scalar, one per component; @p scratch holds 2 N values.
void solve_by_component(BlockSolverBackend& scalar, int dim, int particles, const double* r, double* z,
                        std::vector<double>& scratch);

/// The solver @p choice names for a model of @p particles (Automatic resolved by size).
BlockSolver resolve_block_solver(BlockSolver choice, int particles, int dim);
std::unique_ptr<BlockSolverBackend> make_block_solver(BlockSolver resolved, int amg_cycles);

}  // namespace mesotherm
