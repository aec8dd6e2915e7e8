#pragma once
/// @file jacobian_check.hpp
/// @brief Compares an OdeProblem's analytic Jacobian with finite differences of its RHS, block by block.

#include <map>
#include <string>

#include "mesotherm/ode_problem.hpp"

namespace mesotherm {

/// Largest relative error of each Jacobian block ("x_x", "x_v", ..., "T_T"; row block first).
struct JacobianCheckResult {
    std::map<std::string, double> block_error;  ///< per block, relative to the block's scale
    double max_error = 0.0;                      ///< largest of block_error
    std::string worst_block;                     ///< where max_error occurs
};

/// Options of the finite-difference comparison.
struct JacobianCheckOptions {
    RhsPart part = RhsPart::Full;  ///< which part of the RHS (and its Jacobian) to compare
    double relative_step = 1e-6;  ///< central-difference step, times max(|y_k|, scale of its block)
};

/// Central finite differences of problem.rhs around @p y, column by column, against
/// problem.jacobian and against problem.jacobian_times_vector (reported as block "Jv").
/// A block's error is max |J - J_fd| / max(max |J_fd| in the block, 1e-8 * max |J_fd| in its row
/// block, tiny): blocks that are exactly zero in both report 0. Cost: 2 * size() RHS calls.
JacobianCheckResult check_jacobian(OdeProblem& problem, double t, const double* y,
                                   const JacobianCheckOptions& options = {});

/// "x", "v" or "T".
std::string block_name(Block b);

}  // namespace mesotherm
