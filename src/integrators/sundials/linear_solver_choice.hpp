#pragma once
/// @file linear_solver_choice.hpp
/// @brief What LinearSolver::Automatic means for the implicit SUNDIALS back ends (CVODE, ARKStep).

#include "mesotherm/integrator.hpp"

namespace mesotherm {

/// What LinearSolver::Automatic means for an implicit method on @p problem (Dense up to 100
/// unknowns, Klu up to 300, Gmres above; always Gmres for a problem distributed over several
/// processes, which refuses Dense and Klu); explicit choices are returned unchanged.
LinearSolver resolve_linear_solver(LinearSolver requested, const OdeProblem& problem);

}  // namespace mesotherm
