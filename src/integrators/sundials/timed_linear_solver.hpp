#pragma once
/// @file timed_linear_solver.hpp
/// @brief A SUNLinearSolver that forwards to another one and times its setup and solve.

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

namespace mesotherm {

/// Wraps @p inner (taking ownership: freeing the wrapper frees it) and adds the wall time of
/// every setup and solve to @p seconds, which must outlive the wrapper.
SUNLinearSolver make_timed_linear_solver(SUNLinearSolver inner, double* seconds, SUNContext context);

}  // namespace mesotherm
