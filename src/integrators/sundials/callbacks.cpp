#include "integrators/sundials/callbacks.hpp"

#include <cmath>
#include <exception>

#include <fmt/format.h>
#include <nvector/nvector_serial.h>

#include "integrators/phase_timer.hpp"
#include "integrators/sundials/jacobian_assembler.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

CallbackContext& context_of(void* user_data) { return *static_cast<CallbackContext*>(user_data); }
double* data_of(N_Vector v) { return N_VGetArrayPointer(v); }

/// Runs @p body; maps mesotherm::Error to +1 (recoverable), InternalError, StopRequested and
/// any other exception to -1 (unrecoverable), and returns -1 without running it when a stop is requested.
template <class Body>
int guarded(CallbackContext& context, const char* where, double t, Body&& body) noexcept {
    if (context.stop_flag != nullptr && context.stop_flag->load(std::memory_order_relaxed)) {
        context.record_failure(where, t, "stop requested");
        return -1;
    }
    try {
        body();
        return 0;
    } catch (const InternalError& e) {
        context.record_failure(where, t, e.what());
        return -1;
    } catch (const StopRequested& e) {
        context.record_failure(where, t, e.what());  // the integrator sees the flag and stops
        return -1;
    } catch (const Error& e) {
        context.record_failure(where, t, e.what());
        return 1;
    } catch (const std::exception& e) {
        context.record_failure(where, t, e.what());
        return -1;
    } catch (...) {
        context.record_failure(where, t, "unknown exception");
        return -1;
    }
}

/// Throws a recoverable Error naming the first non-finite entry of @p values.
void require_finite(const double* values, std::int64_t n, const StateLayout& layout, const char* what) {
    for (std::int64_t i = 0; i < n; ++i) {
        if (std::isfinite(values[i])) continue;
        throw Error(fmt::format("{} is not finite ({}) at entry {} ({} block)", what, values[i], i,
                                block_long_name(layout.block_of(i))));
    }
}

int rhs_part(RhsPart part, const char* where, realtype t, N_Vector y, N_Vector ydot, void* user_data) {
    CallbackContext& context = context_of(user_data);
    ScopedPhaseTimer timer(context.seconds.rhs);
    return guarded(context, where, t, [&] {
        context.problem->rhs(t, data_of(y), data_of(ydot), part);
        require_finite(data_of(ydot), context.problem->size(), context.problem->layout(), "the right-hand side");
    });
}

}  // namespace

void CallbackContext::record_failure(const char* where, double t, const std::string& what) {
    try {
        callback_error = fmt::format("{} at t = {}: {}", where, t, what);
    } catch (...) {
        callback_error = "a callback failed (no memory to describe it)";
    }
}

int rhs_full_trampoline(realtype t, N_Vector y, N_Vector ydot, void* user_data) {
    return rhs_part(RhsPart::Full, "rhs", t, y, ydot, user_data);
}
int rhs_explicit_trampoline(realtype t, N_Vector y, N_Vector ydot, void* user_data) {
    return rhs_part(RhsPart::Explicit, "explicit rhs", t, y, ydot, user_data);
}
int rhs_implicit_trampoline(realtype t, N_Vector y, N_Vector ydot, void* user_data) {
    return rhs_part(RhsPart::Implicit, "implicit rhs", t, y, ydot, user_data);
}

int jacobian_trampoline(realtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* user_data,
                        N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
    CallbackContext& context = context_of(user_data);
    ScopedPhaseTimer timer(context.seconds.jacobian);
    return guarded(context, "jacobian", t, [&] {
        require_invariant(context.assembler != nullptr, "Jacobian requested without an assembler");
        context.assembler->assemble(t, data_of(y), jac);
    });
}

int jacobian_times_trampoline(N_Vector v, N_Vector jv, realtype t, N_Vector y, N_Vector /*fy*/,
                              void* user_data, N_Vector /*tmp*/) {
    // Runs inside the Krylov solve, whose time is counted as linear_solve.
    CallbackContext& context = context_of(user_data);
    ScopedPhaseTimer timer(context.seconds.jacobian_product);
    return guarded(context, "jacobian-vector product", t, [&] {
        context.problem->jacobian_times_vector(t, data_of(y), data_of(v), data_of(jv), context.jacobian_part);
        require_finite(data_of(jv), context.problem->size(), context.problem->layout(), "the Jacobian-vector product");
    });
}

int preconditioner_setup_trampoline(realtype t, N_Vector y, N_Vector /*fy*/, booleantype jok,
                                    booleantype* jacobian_current, realtype gamma, void* user_data) {
    CallbackContext& context = context_of(user_data);
    ScopedPhaseTimer timer(context.seconds.jacobian);
    return guarded(context, "preconditioner setup", t, [&] {
        // jacobian_current false tells SUNDIALS the data is old: a Newton failure then brings
        // a fresh setup (jok false) instead of a smaller step.
        if (jok && context.problem->preconditioner_rescale(gamma, context.jacobian_part)) {
            *jacobian_current = SUNFALSE;
            ++context.preconditioner_rescales;
            return;
        }
        *jacobian_current = SUNTRUE;
        context.problem->preconditioner_setup(t, data_of(y), gamma, context.jacobian_part);
    });
}

int preconditioner_solve_trampoline(realtype t, N_Vector /*y*/, N_Vector /*fy*/, N_Vector r, N_Vector z,
                                    realtype /*gamma*/, realtype /*delta*/, int /*lr*/, void* user_data) {
    CallbackContext& context = context_of(user_data);
    ScopedPhaseTimer timer(context.seconds.preconditioner_solve);
    return guarded(context, "preconditioner solve", t, [&] {
        context.problem->preconditioner_solve(data_of(r), data_of(z));
        require_finite(data_of(z), context.problem->size(), context.problem->layout(), "the preconditioner solve");
    });
}

void error_handler_trampoline(int error_code, const char* module, const char* function, char* message,
                              void* user_data) {
    if (error_code >= 0) return;  // warnings are not failures; keep stderr quiet
    try {
        context_of(user_data).solver_message =
            fmt::format("{} in {}: {}", module ? module : "SUNDIALS", function ? function : "?",
                        message ? message : "");
    } catch (...) {
        // Nothing may escape into C; losing the message is the lesser evil.
    }
}

}  // namespace mesotherm
