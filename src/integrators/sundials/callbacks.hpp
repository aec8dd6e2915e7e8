#pragma once
/// @file callbacks.hpp
/// @brief C-callable trampolines from SUNDIALS into an OdeProblem. Every trampoline catches
///        all exceptions: mesotherm::Error becomes a recoverable failure (+1, SUNDIALS may
///        retry with a smaller step); mesotherm::InternalError (a programming error) and
///        anything else an unrecoverable one (-1), as is a raised stop flag (checked on entry,
///        so a stop never waits for more than one evaluation). The message is kept so that
///        the error thrown after a failed solve names the cause.

#include <atomic>
#include <string>

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "mesotherm/ode_problem.hpp"

namespace mesotherm {

class JacobianAssembler;

/// Wall time spent per phase (seconds), filled by the trampolines and the timed solver.
struct PhaseSeconds {
    double rhs = 0.0;           ///< in OdeProblem::rhs
    double jacobian = 0.0;      ///< in Jacobian assembly and preconditioner setup
    double linear_solve = 0.0;  ///< in linear-solver setup and solve
    double jacobian_product = 0.0;       ///< in Jacobian-vector products (inside linear_solve)
    double preconditioner_solve = 0.0;   ///< in preconditioner solves (inside linear_solve)
};

/// What the trampolines reach through SUNDIALS' user_data pointer; one per integrator.
struct CallbackContext {
    OdeProblem* problem = nullptr;
    RhsPart jacobian_part = RhsPart::Full;   ///< part whose Jacobian the Newton iteration needs
    JacobianAssembler* assembler = nullptr;  ///< set for matrix-based linear solvers
    PhaseSeconds seconds;                    ///< per-phase wall time
    std::int64_t preconditioner_rescales = 0;  ///< setups served by OdeProblem::preconditioner_rescale
    std::string callback_error;              ///< last exception caught in a callback
    std::string solver_message;              ///< last error reported by SUNDIALS itself
    const std::atomic<bool>* stop_flag = nullptr;  ///< raised: every callback returns -1 at once

    /// Remembers a callback failure as "<where> at t = <t>: <what>".
    void record_failure(const char* where, double t, const std::string& what);
};

/// SUNDIALS RHS callbacks (CVRhsFn / ARKRhsFn) for each part of f. They also reject
/// non-finite results (recoverable), so a NaN never enters the solver silently.
int rhs_full_trampoline(realtype t, N_Vector y, N_Vector ydot, void* user_data);
int rhs_explicit_trampoline(realtype t, N_Vector y, N_Vector ydot, void* user_data);
int rhs_implicit_trampoline(realtype t, N_Vector y, N_Vector ydot, void* user_data);
/// Jacobian callback (CVLsJacFn / ARKLsJacFn): assembles CallbackContext::jacobian_part.
int jacobian_trampoline(realtype t, N_Vector y, N_Vector fy, SUNMatrix jac, void* user_data,
                        N_Vector tmp1, N_Vector tmp2, N_Vector tmp3);
/// Jacobian-vector product (CVLsJacTimesVecFn / ARKLsJacTimesVecFn).
int jacobian_times_trampoline(N_Vector v, N_Vector jv, realtype t, N_Vector y, N_Vector fy,
                              void* user_data, N_Vector tmp);
/// Preconditioner setup (CVLsPrecSetupFn / ARKLsPrecSetupFn): rescales the last one to the new
/// gamma when SUNDIALS allows it (jok) and the problem can, else recomputes.
int preconditioner_setup_trampoline(realtype t, N_Vector y, N_Vector fy, booleantype jok,
                                    booleantype* jacobian_current, realtype gamma, void* user_data);
/// Preconditioner solve (CVLsPrecSolveFn / ARKLsPrecSolveFn).
int preconditioner_solve_trampoline(realtype t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z,
                                    realtype gamma, realtype delta, int lr, void* user_data);
/// Error handler (CVErrHandlerFn / ARKErrHandlerFn): records errors instead of printing.
void error_handler_trampoline(int error_code, const char* module, const char* function, char* message,
                              void* user_data);

}  // namespace mesotherm
