#include "linear/block_solver.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {

BlockSolver resolve_block_solver(BlockSolver choice, int particles, int dim) {
    if (choice != BlockSolver::Automatic) return choice;
    return particles <= largest_sparse_lu_preconditioner(dim) ? BlockSolver::SparseLu : BlockSolver::Amg;
}

std::unique_ptr<BlockSolverBackend> make_block_solver(BlockSolver resolved, int amg_cycles) {
    switch (resolved) {
    case BlockSolver::SparseLu: return make_sparse_lu_block_solver();
    case BlockSolver::Amg: return make_amg_block_solver(amg_cycles);
    case BlockSolver::Automatic: break;
    }
    throw Error("block solver: resolve Automatic before making one");
}

std::string to_string(BlockSolver solver) { return name_of(block_solver_names, solver); }
std::string to_string(VelocityBlock block) { return name_of(velocity_block_names, block); }
VelocityBlock parse_velocity_block(const std::string& name) {
    return parse_enum(velocity_block_names, name, "velocity block");
}
BlockSolver parse_block_solver(const std::string& name) { return parse_enum(block_solver_names, name, "preconditioner"); }

}  // namespace mesotherm
