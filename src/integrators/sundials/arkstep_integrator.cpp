// ARKODE ARKStep back end: DIRK on the full f (fe = null, fi = f) or IMEX with
// fe = RhsPart::Explicit and fi = RhsPart::Implicit; Newton with a dense, KLU or GMRES
// linear solver on the implicit part's Jacobian.

#include <cmath>
#include <cstdlib>
#include <memory>

#include <arkode/arkode_arkstep.h>
#include <fmt/format.h>

#include "integrators/backends.hpp"
#include "integrators/sundials/linear_solver_choice.hpp"
#include "integrators/sundials/sundials_integrator.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

class ArkstepIntegrator final : public SundialsIntegrator {
public:
    ArkstepIntegrator(OdeProblem& problem, const IntegratorOptions& options, double t0, const double* y0)
        : SundialsIntegrator(problem, options, t0, y0), imex_(options.method == Method::ArkodeImex) {
        solver_memory_ = ARKStepCreate(explicit_rhs(), implicit_rhs(), t0, y_, context_);
        if (solver_memory_ == nullptr) throw Error("ARKStepCreate failed");
        solver_free_ = ARKStepFree;
        check(ARKStepSetErrHandlerFn(solver_memory_, error_handler_trampoline, &callbacks_), "ARKStepSetErrHandlerFn");
        check(ARKStepSetUserData(solver_memory_, &callbacks_), "ARKStepSetUserData");
        check(ARKStepSVtolerances(solver_memory_, options.rtol, absolute_tolerances()), "ARKStepSVtolerances");
        if (options.initial_step > 0.0) check(ARKStepSetInitStep(solver_memory_, options.initial_step), "ARKStepSetInitStep");
        if (options.max_step > 0.0) check(ARKStepSetMaxStep(solver_memory_, options.max_step), "ARKStepSetMaxStep");
        if (options.dt > 0.0) {
            check(ARKStepSetFixedStep(solver_memory_, options.dt), "ARKStepSetFixedStep");
            description_ += " (fixed step)";
        }
        check(ARKStepSetMaxNumSteps(solver_memory_, options.max_steps), "ARKStepSetMaxNumSteps");
        if (!imex_) {
            // ARKODE's default 4th-order DIRK (SDIRK-5-3-4) fails its error test repeatedly on
            // stiff viscous cases, whatever h; this ESDIRK (also 4th order, L-stable, stiffly
            // accurate, stage order 2) does not (docs/comparing.md, "arkode-dirk on stiff cases").
            check(ARKStepSetTableNum(solver_memory_, ARKODE_ESDIRK436L2SA_6_3_4, ARKODE_ERK_NONE),
                  "ARKStepSetTableNum");
        }

        const LinearSolver kind = resolve_linear_solver(options.linear_solver, problem);
        build_linear_solver(kind, imex_ ? RhsPart::Implicit : RhsPart::Full);
        check(ARKStepSetLinearSolver(solver_memory_, linear_solver_, matrix_), "ARKStepSetLinearSolver");
        if (matrix_ != nullptr) {
            check(ARKStepSetJacFn(solver_memory_, jacobian_trampoline), "ARKStepSetJacFn");
        } else {
            check(ARKStepSetJacTimes(solver_memory_, nullptr, jacobian_times_trampoline), "ARKStepSetJacTimes");
            if (options.use_preconditioner)
                check(ARKStepSetPreconditioner(solver_memory_, preconditioner_setup_trampoline,
                                               preconditioner_solve_trampoline),
                      "ARKStepSetPreconditioner");
            check(ARKStepSetEpsLin(solver_memory_, options.linear_tolerance), "ARKStepSetEpsLin");
        }
        if (matrix_ != nullptr) {
            // The default 2/(1 + gamma ratio) scaling of the Newton correction is a BDF
            // heuristic; with a stale matrix in a DIRK/ARK stage it biases the first
            // iterate, which the convergence test then accepts. Measured on an undamped
            // chain at rtol 1e-8: energy error 2e-5 with scaling, 2e-10 without.
            check(ARKStepSetLinearSolutionScaling(solver_memory_, SUNFALSE), "ARKStepSetLinearSolutionScaling");
        }
        if (options.implicit_is_linear) {
            // One Newton iteration per stage; the Jacobian may still depend on time.
            check(ARKStepSetLinear(solver_memory_, 1), "ARKStepSetLinear");
            description_ += " (linear implicit part)";
        }
    }


private:
    ARKRhsFn explicit_rhs() const { return imex_ ? rhs_explicit_trampoline : nullptr; }
    ARKRhsFn implicit_rhs() const { return imex_ ? rhs_implicit_trampoline : rhs_full_trampoline; }

    int evolve_one_step(double t_out, double& t_reached) override {
        return ARKStepEvolve(solver_memory_, t_out, y_, &t_reached, ARK_ONE_STEP);
    }
    void set_stop_time(double t_stop) override { check(ARKStepSetStopTime(solver_memory_, t_stop), "ARKStepSetStopTime"); }
    void interpolate(double t, N_Vector out) override { check(ARKStepGetDky(solver_memory_, t, 0, out), "ARKStepGetDky"); }
    void reinitialize(double t) override {
        check(ARKStepReInit(solver_memory_, explicit_rhs(), implicit_rhs(), t, y_), "ARKStepReInit");
    }
    double solver_time() const override {
        double t = 0.0;
        // Only used in messages: a failure here must not hide the error being reported.
        if (ARKStepGetCurrentTime(solver_memory_, &t) != 0) return std::nan("");
        return t;
    }
    std::string flag_name(int flag) const override { return take_sundials_string(ARKStepGetReturnFlagName(flag)); }
    int too_much_work_flag() const override { return ARK_TOO_MUCH_WORK; }

    void collect_solver_stats(IntegratorStats& s) const override {
        auto get = [this](int (*fn)(void*, long*), const char* name) { return sundials_counter(solver_memory_, fn, name); };
        s.steps = get(ARKStepGetNumSteps, "ARKStepGetNumSteps");
        s.error_test_failures = get(ARKStepGetNumErrTestFails, "ARKStepGetNumErrTestFails");
        s.convergence_failures = get(ARKStepGetNumNonlinSolvConvFails, "ARKStepGetNumNonlinSolvConvFails");
        s.failed_steps = s.error_test_failures + s.convergence_failures;
        long explicit_evaluations = 0, implicit_evaluations = 0;
        const int flag = ARKStepGetNumRhsEvals(solver_memory_, &explicit_evaluations, &implicit_evaluations);
        if (flag != 0) throw InternalError(fmt::format("ARKStepGetNumRhsEvals failed with return code {}", flag));
        s.rhs_evaluations = explicit_evaluations + implicit_evaluations;
        s.newton_iterations = get(ARKStepGetNumNonlinSolvIters, "ARKStepGetNumNonlinSolvIters");
        if (linear_solver_ == nullptr) return;
        s.rhs_evaluations += get(ARKStepGetNumLinRhsEvals, "ARKStepGetNumLinRhsEvals");
        s.jacobian_setups = get(ARKStepGetNumJacEvals, "ARKStepGetNumJacEvals");
        s.preconditioner_setups = get(ARKStepGetNumPrecEvals, "ARKStepGetNumPrecEvals");
        s.preconditioner_solves = get(ARKStepGetNumPrecSolves, "ARKStepGetNumPrecSolves");
        s.linear_iterations = get(ARKStepGetNumLinIters, "ARKStepGetNumLinIters");
        s.jacobian_products = get(ARKStepGetNumJtimesEvals, "ARKStepGetNumJtimesEvals");
    }

    bool imex_;
};

std::unique_ptr<Integrator> make_arkstep_integrator(OdeProblem& problem, const IntegratorOptions& options,
                                                    double t0, const double* y0) {
    return std::make_unique<ArkstepIntegrator>(problem, options, t0, y0);
}

}  // namespace

std::vector<IntegratorBackend> arkstep_backends() {
    return {{Method::ArkodeDirk, true, true, StepControl::AdaptiveOrFixed, make_arkstep_integrator},
            {Method::ArkodeImex, true, true, StepControl::AdaptiveOrFixed, make_arkstep_integrator}};
}

}  // namespace mesotherm
