#include "integrators/sundials/sundials_integrator.hpp"

#include <cstdlib>

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nvector/nvector_parallel.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "integrators/phase_timer.hpp"
#include "integrators/sundials/linear_solver_choice.hpp"
#include "integrators/sundials/timed_linear_solver.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/parallel/communicator.hpp"

namespace mesotherm {

std::string take_sundials_string(char* text) {
    std::string result = text ? text : "unknown flag";
    std::free(text);
    return result;
}

std::int64_t sundials_counter(void* memory, int (*get)(void*, long*), const char* name) {
    long value = 0;
    const int flag = get(memory, &value);
    if (flag != 0) throw InternalError(fmt::format("{} failed with return code {}", name, flag));
    return static_cast<std::int64_t>(value);
}

SundialsIntegrator::SundialsIntegrator(OdeProblem& problem, const IntegratorOptions& options, double t0,
                                       const double* y0)
    : problem_(problem), options_(options), time_(t0), reached_(t0) {
    // One context per integrator: nothing is shared between instances or threads.
    if (SUNContext_Create(nullptr, &context_) != 0 || context_ == nullptr)
        throw Error("SUNContext_Create failed");
    const StateLayout layout = problem.layout();
    const sunindextype n = layout.size();
    // A distributed problem: this process's part of a vector spread over the communicator.
    const Communicator* communicator = problem.communicator();
    auto make_vector = [&]() -> N_Vector {
        if (communicator == nullptr) return N_VNew_Serial(n, context_);
        return N_VNew_Parallel(communicator->handle(), n, problem.global_size(), context_);
    };
    y_ = make_vector();
    output_ = make_vector();
    atol_ = make_vector();
    if (y_ == nullptr || output_ == nullptr || atol_ == nullptr) {
        // The destructor does not run for a throwing constructor: free here.
        if (y_) N_VDestroy(y_);
        if (output_) N_VDestroy(output_);
        if (atol_) N_VDestroy(atol_);
        SUNContext_Free(&context_);
        throw Error(fmt::format("could not allocate SUNDIALS vectors of length {}", n));
    }
    std::copy(y0, y0 + n, N_VGetArrayPointer(y_));
    double* atol = N_VGetArrayPointer(atol_);
    std::fill(atol + layout.offset(Block::Position), atol + layout.offset(Block::Velocity), options.atol_position);
    std::fill(atol + layout.offset(Block::Velocity), atol + layout.offset(Block::Temperature),
              options.atol_velocity);
    std::fill(atol + layout.offset(Block::Temperature), atol + n, options.atol_temperature);
    callbacks_.problem = &problem;
    description_ = to_string(options.method);
}

SundialsIntegrator::~SundialsIntegrator() {
    // The package memory first, then what it referenced.
    if (solver_memory_ && solver_free_) solver_free_(&solver_memory_);
    if (linear_solver_) SUNLinSolFree(linear_solver_);
    if (matrix_) SUNMatDestroy(matrix_);
    if (nonlinear_solver_) SUNNonlinSolFree(nonlinear_solver_);
    N_VDestroy(atol_);
    N_VDestroy(output_);
    N_VDestroy(y_);
    SUNContext_Free(&context_);
}

void SundialsIntegrator::check(int flag, const char* call) const {
    if (flag >= 0) return;
    std::string message = fmt::format("{}: {} failed with {} ({})", description_, call, flag_name(flag), flag);
    if (!callbacks_.solver_message.empty()) message += "; " + callbacks_.solver_message;
    throw Error(message);
}

void SundialsIntegrator::build_linear_solver(LinearSolver kind, RhsPart part) {
    const sunindextype n = problem_.size();
    callbacks_.jacobian_part = part;
    SUNLinearSolver inner = nullptr;
    switch (kind) {
    case LinearSolver::Dense:
        matrix_ = SUNDenseMatrix(n, n, context_);
        if (matrix_) inner = SUNLinSol_Dense(y_, matrix_, context_);
        break;
    case LinearSolver::Klu:
        // Capacity grows on the first assembly; n covers the diagonal at least.
        matrix_ = SUNSparseMatrix(n, n, n, CSR_MAT, context_);
        if (matrix_) inner = SUNLinSol_KLU(y_, matrix_, context_);
        klu_ = inner;
        break;
    case LinearSolver::Gmres:
        inner = SUNLinSol_SPGMR(y_, preconditioning_type(), options_.krylov_dimension, context_);
        break;
    case LinearSolver::Automatic: throw InternalError("unresolved automatic linear solver");
    }
    if (inner == nullptr)
        throw Error(fmt::format("{}: could not create the {} linear solver for {} unknowns", description_,
                                to_string(kind), n));
    linear_solver_ = make_timed_linear_solver(inner, &callbacks_.seconds.linear_solve, context_);
    if (matrix_) {
        assembler_ = std::make_unique<JacobianAssembler>(problem_, part, klu_);
        callbacks_.assembler = assembler_.get();
    }
    description_ += " + " + to_string(kind);
    if (kind == LinearSolver::Gmres && options_.use_preconditioner)
        description_ += " (" + to_string(options_.preconditioner_side) + "-preconditioned)";
}

int SundialsIntegrator::preconditioning_type() const {
    if (!options_.use_preconditioner) return SUN_PREC_NONE;
    return options_.preconditioner_side == PreconditionerSide::Right ? SUN_PREC_RIGHT : SUN_PREC_LEFT;
}

double SundialsIntegrator::step_horizon() const {
    if (options_.max_step > 0.0) return options_.max_step;
    if (options_.initial_step > 0.0) return 100.0 * options_.initial_step;
    return 1.0;
}

const double* SundialsIntegrator::state() const {
    return N_VGetArrayPointer(showing_output_ ? output_ : y_);
}

void SundialsIntegrator::set_stop_flag(const std::atomic<bool>* flag) {
    Integrator::set_stop_flag(flag);
    callbacks_.stop_flag = flag;
}

void SundialsIntegrator::show_last_step() {
    time_ = reached_;
    showing_output_ = false;
}

void SundialsIntegrator::throw_stop() const {
    throw StopRequested(fmt::format("{}: stopped on request at t = {}", description_, reached_));
}

void SundialsIntegrator::take_one_step(double t_out, double t_target) {
    if (stop_requested()) {
        show_last_step();
        throw_stop();
    }
    if (steps_this_call_ >= options_.max_steps) {
        std::string message = fmt::format("{}: too much work: {} internal steps (max_steps) did not reach t = {}; "
                                          "stopped at t = {} ({})",
                                          description_, options_.max_steps, t_target, solver_time(),
                                          flag_name(too_much_work_flag()));
        time_ = reached_;  // the last successful step, which y_ holds
        showing_output_ = false;
        // Steps that kept shrinking because a callback failed point at the real cause.
        if (!last_recovered_error_.empty()) message += "; last recovered failure: " + last_recovered_error_;
        throw Error(message);
    }
    double t_reached = reached_;
    const int flag = evolve_one_step(t_out, t_reached);
    if (flag < 0) {
        // SUNDIALS leaves the last successful step in y_ (ARKODE's current time may be a
        // failed stage's): expose that step with its own time.
        show_last_step();
        // A raised stop flag made a callback return -1: not a failure.
        if (stop_requested()) throw_stop();
        throw_failure(flag, t_target);
    }
    reached_ = t_reached;
    ++steps_this_call_;
    if (!callbacks_.callback_error.empty()) last_recovered_error_ = callbacks_.callback_error;
    callbacks_.callback_error.clear();  // recovered from; do not blame later failures on it
    callbacks_.solver_message.clear();
    problem_.step_accepted(t_reached, N_VGetArrayPointer(y_));
    try {
        check_step(t_reached, N_VGetArrayPointer(y_));
    } catch (...) {
        show_last_step();
        throw;
    }
}

void SundialsIntegrator::throw_failure(int flag, double t_out) const {
    std::string message = fmt::format("{} failed at t = {} while advancing to t = {}: {} (return code {}); "
                                      "last successful step at t = {}",
                                      description_, solver_time(), t_out, flag_name(flag), flag, reached_);
    if (!callbacks_.solver_message.empty()) message += "; solver: " + callbacks_.solver_message;
    message += "; cause: " +
               (callbacks_.callback_error.empty() ? std::string("no callback reported an error")
                                                  : callbacks_.callback_error);
    throw Error(message);
}

void SundialsIntegrator::advance_to(double t) {
    ScopedPhaseTimer timer(total_seconds_);
    require(std::isfinite(t) && t >= time_,
            fmt::format("{}: advance_to({}) is before the current time {}", description_, t, time_));
    if (t == time_) return;
    steps_this_call_ = 0;
    last_recovered_error_.clear();
    if (options_.stop_at_output) {
        set_stop_time(t);
        while (reached_ < t) take_one_step(t, t);
        time_ = t;
        showing_output_ = false;
        return;
    }
    while (reached_ < t) take_one_step(t, t);
    interpolate(t, output_);
    time_ = t;
    showing_output_ = true;
}

void SundialsIntegrator::step() {
    ScopedPhaseTimer timer(total_seconds_);
    steps_this_call_ = 0;
    const double from = reached_;
    // Any stop time from advance_to() is lifted by moving it out of reach.
    if (options_.stop_at_output) set_stop_time(std::numeric_limits<double>::max());
    take_one_step(from + step_horizon(), from + step_horizon());
    time_ = reached_;
    showing_output_ = false;
}

void SundialsIntegrator::reset(double t, const double* y) {
    require(std::isfinite(t), fmt::format("{}: reset to a non-finite time {}", description_, t));
    const sunindextype n = problem_.size();
    for (sunindextype i = 0; i < n; ++i)
        require(std::isfinite(y[i]), fmt::format("{}: reset state entry {} is not finite ({})", description_, i, y[i]));
    std::copy(y, y + n, N_VGetArrayPointer(y_));
    reinitialize(t);
    time_ = t;
    reached_ = t;
    showing_output_ = false;
    callbacks_.seconds = PhaseSeconds{};
    callbacks_.preconditioner_rescales = 0;
    callbacks_.callback_error.clear();
    callbacks_.solver_message.clear();
    last_recovered_error_.clear();
    total_seconds_ = 0.0;
    if (assembler_) assembler_->reset_counters();
}

IntegratorStats SundialsIntegrator::stats() const {
    IntegratorStats s;
    collect_solver_stats(s);
    s.neighbor_rebuilds = problem_.neighbor_rebuilds();
    s.refused_states = problem_.refused_states();
    s.trial_rebuilds = problem_.trial_rebuilds();
    s.model_evaluations = problem_.model_evaluations();
    s.klu_symbolic_analyses = assembler_ ? assembler_->symbolic_analyses() : 0;
    s.preconditioner_rescales = callbacks_.preconditioner_rescales;
    s.rhs_seconds = callbacks_.seconds.rhs;
    s.jacobian_seconds = callbacks_.seconds.jacobian;
    s.linear_solve_seconds = callbacks_.seconds.linear_solve;
    s.jacobian_product_seconds = callbacks_.seconds.jacobian_product;
    s.preconditioner_solve_seconds = callbacks_.seconds.preconditioner_solve;
    s.total_seconds = total_seconds_;
    return s;
}

LinearSolver resolve_linear_solver(LinearSolver requested, const OdeProblem& problem) {
    if (problem.global_size() != problem.size()) {
        // Distributed: no process holds the whole Jacobian for a direct factorisation.
        require(requested == LinearSolver::Automatic || requested == LinearSolver::Gmres,
                fmt::format("integrator.linear_solver = \"{}\" needs the whole Jacobian on one process; a run on "
                            "several MPI processes solves with gmres (the default there)",
                            to_string(requested)));
        return LinearSolver::Gmres;
    }
    const std::int64_t size = problem.size();
    if (requested != LinearSolver::Automatic) return requested;
    // Dense LU is cheapest for tiny systems; then sparse LU, until its fill-in costs more than
    // GMRES with the block preconditioner (equal at about 300 unknowns with the scalar velocity
    // block: docs/performance.md, "Crossovers of auto").
    if (size <= 100) return LinearSolver::Dense;
    return size <= 300 ? LinearSolver::Klu : LinearSolver::Gmres;
}

}  // namespace mesotherm
