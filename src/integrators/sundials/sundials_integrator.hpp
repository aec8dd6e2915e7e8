#pragma once
/// @file sundials_integrator.hpp
/// @brief What the CVODE, ERKStep and ARKStep back ends share: the context and vectors,
///        tolerances, linear solvers, the one-step loop with step_accepted(), error reports
///        and statistics. Derived classes supply the package-specific calls.

#include <cstdint>
#include <memory>
#include <string>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include "integrators/sundials/callbacks.hpp"
#include "integrators/sundials/jacobian_assembler.hpp"
#include "mesotherm/integrator.hpp"

namespace mesotherm {

/// A string SUNDIALS malloc'ed (e.g. a return-flag name), copied and freed.
std::string take_sundials_string(char* text);

/// One `long` counter of solver memory @p memory read with getter @p get, named @p name in
/// the InternalError thrown when the getter fails (a programming error: wrong memory, no
/// linear solver attached).
std::int64_t sundials_counter(void* memory, int (*get)(void*, long*), const char* name);

/// Base of the SUNDIALS back ends.
///
/// advance_to(t) loops single internal steps (CV_ONE_STEP / ARK_ONE_STEP) so that
/// problem.step_accepted() runs after each; with options.stop_at_output the solver's stop
/// time is t, otherwise the output is the solver's interpolant at t (GetDky). The step
/// limit options.max_steps is enforced here, per advance_to() call.
class SundialsIntegrator : public Integrator {
public:
    ~SundialsIntegrator() override;
    SundialsIntegrator(const SundialsIntegrator&) = delete;
    SundialsIntegrator& operator=(const SundialsIntegrator&) = delete;

    void advance_to(double t) override;
    void step() override;
    double time() const override { return time_; }
    const double* state() const override;
    IntegratorStats stats() const override;
    void reset(double t, const double* y) override;
    std::string description() const override { return description_; }
    void set_stop_flag(const std::atomic<bool>* flag) override;

protected:
    SundialsIntegrator(OdeProblem& problem, const IntegratorOptions& options, double t0, const double* y0);

    /// One internal step towards @p t_out; returns the SUNDIALS flag, sets @p t_reached.
    virtual int evolve_one_step(double t_out, double& t_reached) = 0;
    /// Sets the solver's stop time.
    virtual void set_stop_time(double t_stop) = 0;
    /// Interpolates the solution at @p t into @p out.
    virtual void interpolate(double t, N_Vector out) = 0;
    /// Restarts the solver from (t, y_).
    virtual void reinitialize(double t) = 0;
    /// The solver's internal time (for messages; loops use the time steps return).
    virtual double solver_time() const = 0;
    /// Name of a return flag (e.g. "CV_TOO_MUCH_WORK").
    virtual std::string flag_name(int flag) const = 0;
    /// The package's "too much work" flag, used for the max_steps error.
    virtual int too_much_work_flag() const = 0;
    /// Copies the package's counters into @p stats.
    virtual void collect_solver_stats(IntegratorStats& stats) const = 0;

    /// Creates the matrix, the linear solver and (for matrix-based solvers) the assembler
    /// for the Jacobian of @p part; results in matrix_ (null for Gmres) and linear_solver_.
    void build_linear_solver(LinearSolver kind, RhsPart part);
    /// Throws mesotherm::Error when a set-up call returned a nonzero flag.
    void check(int flag, const char* call) const;

    /// Absolute tolerances per block: x, v and T entries get their own atol.
    N_Vector absolute_tolerances() const { return atol_; }
    /// Step horizon for step() when no output time is known (first-step estimate).
    double step_horizon() const;
    /// SUN_PREC_NONE, SUN_PREC_LEFT or SUN_PREC_RIGHT for the options.
    int preconditioning_type() const;

    OdeProblem& problem_;
    IntegratorOptions options_;
    SUNContext context_ = nullptr;  ///< declared first: destroyed last
    N_Vector y_ = nullptr;          ///< the solver's state
    N_Vector output_ = nullptr;     ///< interpolated output (stop_at_output == false)
    N_Vector atol_ = nullptr;
    SUNMatrix matrix_ = nullptr;
    SUNLinearSolver linear_solver_ = nullptr;  ///< owned (timed wrapper)
    SUNNonlinearSolver nonlinear_solver_ = nullptr;  ///< owned when the back end attached one
    SUNLinearSolver klu_ = nullptr;  ///< the KLU solver inside linear_solver_, not owned
    std::unique_ptr<JacobianAssembler> assembler_;
    CallbackContext callbacks_;
    std::string description_;
    void* solver_memory_ = nullptr;  ///< CVODE / ERKStep / ARKStep memory
    /// Frees solver_memory_ (CVodeFree, ERKStepFree or ARKStepFree); set by the derived
    /// constructor right after creation so that the base destructor frees it first, also
    /// when a later set-up call throws.
    void (*solver_free_)(void**) = nullptr;

private:
    void take_one_step(double t_out, double t_target);
    /// Shows the last successful step (y_ at reached_) as state() and time().
    void show_last_step();
    [[noreturn]] void throw_stop() const;
    [[noreturn]] void throw_failure(int flag, double t_out) const;

    double time_ = 0.0;           ///< time of state()
    double reached_ = 0.0;        ///< time returned by the last step (exactly t at a stop time)
    bool showing_output_ = false; ///< state() is output_ rather than y_
    std::int64_t steps_this_call_ = 0;
    std::string last_recovered_error_;  ///< a callback failure SUNDIALS recovered from in this call
    double total_seconds_ = 0.0;
};

}  // namespace mesotherm
