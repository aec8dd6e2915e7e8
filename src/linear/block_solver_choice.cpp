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

std::string to_string(BlockSolver solver) {
    switch (solver) {
    case BlockSolver::Automatic: return "auto";
    case BlockSolver::SparseLu: return "lu";
    case BlockSolver::Amg: return "amg";
    }
    return "?";
}

std::string to_string(VelocityBlock block) {
    switch (block) {
    case VelocityBlock::Scalar: return "scalar";
    case VelocityBlock::Compact: return "compact";
    case VelocityBlock::Exact: return "exact";
    }
    return "?";
}

VelocityBlock parse_velocity_block(const std::string& name) {
    for (VelocityBlock block : {VelocityBlock::Scalar, VelocityBlock::Compact, VelocityBlock::Exact})
        if (name == to_string(block)) return block;
    throw Error("unknown velocity block '" + name + "' (known: scalar, compact, exact)");
}

BlockSolver parse_block_solver(const std::string& name) {
    if (name == "auto") return BlockSolver::Automatic;
    if (name == "lu") return BlockSolver::SparseLu;
    if (name == "amg") return BlockSolver::Amg;
    throw Error("unknown preconditioner '" + name + "' (known: auto, lu, amg)");
}

}  // namespace mesotherm
