// CVODE back end: BDF (stiff, Newton with a dense, KLU or GMRES linear solver) and Adams
// (non-stiff; fixed-point iteration unless a linear solver is asked for explicitly).

#include <cmath>
#include <cstdlib>
#include <memory>

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "integrators/backends.hpp"
#include "integrators/sundials/linear_solver_choice.hpp"
#include "integrators/sundials/sundials_integrator.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

class CvodeIntegrator final : public SundialsIntegrator {
public:
    CvodeIntegrator(OdeProblem& problem, const IntegratorOptions& options, double t0, const double* y0)
        : SundialsIntegrator(problem, options, t0, y0) {
        const bool bdf = options.method == Method::CvodeBdf;
        solver_memory_ = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, context_);
        if (solver_memory_ == nullptr) throw Error("CVodeCreate failed");
        solver_free_ = CVodeFree;
        check(CVodeSetErrHandlerFn(solver_memory_, error_handler_trampoline, &callbacks_), "CVodeSetErrHandlerFn");
        check(CVodeInit(solver_memory_, rhs_full_trampoline, t0, y_), "CVodeInit");
        check(CVodeSetUserData(solver_memory_, &callbacks_), "CVodeSetUserData");
        check(CVodeSVtolerances(solver_memory_, options.rtol, absolute_tolerances()), "CVodeSVtolerances");
        if (options.initial_step > 0.0) check(CVodeSetInitStep(solver_memory_, options.initial_step), "CVodeSetInitStep");
        if (options.max_step > 0.0) check(CVodeSetMaxStep(solver_memory_, options.max_step), "CVodeSetMaxStep");
        // max_steps is enforced per advance_to() by the one-step loop; this is a backstop.
        check(CVodeSetMaxNumSteps(solver_memory_, options.max_steps), "CVodeSetMaxNumSteps");

        if (!bdf && options.linear_solver == LinearSolver::Automatic) {
            nonlinear_solver_ = SUNNonlinSol_FixedPoint(y_, 0, context_);
            if (nonlinear_solver_ == nullptr) throw Error("SUNNonlinSol_FixedPoint failed");
            check(CVodeSetNonlinearSolver(solver_memory_, nonlinear_solver_), "CVodeSetNonlinearSolver");
            description_ += " + fixed-point";
            return;
        }
        const LinearSolver kind = resolve_linear_solver(options.linear_solver, problem);
        build_linear_solver(kind, RhsPart::Full);
        check(CVodeSetLinearSolver(solver_memory_, linear_solver_, matrix_), "CVodeSetLinearSolver");
        if (matrix_ != nullptr) {
            check(CVodeSetJacFn(solver_memory_, jacobian_trampoline), "CVodeSetJacFn");
        } else {
            check(CVodeSetJacTimes(solver_memory_, nullptr, jacobian_times_trampoline), "CVodeSetJacTimes");
            if (options.use_preconditioner)
                check(CVodeSetPreconditioner(solver_memory_, preconditioner_setup_trampoline,
                                             preconditioner_solve_trampoline),
                      "CVodeSetPreconditioner");
            check(CVodeSetEpsLin(solver_memory_, options.linear_tolerance), "CVodeSetEpsLin");
        }
    }


private:
    int evolve_one_step(double t_out, double& t_reached) override {
        return CVode(solver_memory_, t_out, y_, &t_reached, CV_ONE_STEP);
    }
    void set_stop_time(double t_stop) override { check(CVodeSetStopTime(solver_memory_, t_stop), "CVodeSetStopTime"); }
    void interpolate(double t, N_Vector out) override { check(CVodeGetDky(solver_memory_, t, 0, out), "CVodeGetDky"); }
    void reinitialize(double t) override { check(CVodeReInit(solver_memory_, t, y_), "CVodeReInit"); }
    double solver_time() const override {
        double t = 0.0;
        // Only used in messages: a failure here must not hide the error being reported.
        if (CVodeGetCurrentTime(solver_memory_, &t) != 0) return std::nan("");
        return t;
    }
    std::string flag_name(int flag) const override { return take_sundials_string(CVodeGetReturnFlagName(flag)); }
    int too_much_work_flag() const override { return CV_TOO_MUCH_WORK; }

    void collect_solver_stats(IntegratorStats& s) const override {
        auto get = [this](int (*fn)(void*, long*), const char* name) { return sundials_counter(solver_memory_, fn, name); };
        s.steps = get(CVodeGetNumSteps, "CVodeGetNumSteps");
        s.error_test_failures = get(CVodeGetNumErrTestFails, "CVodeGetNumErrTestFails");
        s.convergence_failures = get(CVodeGetNumNonlinSolvConvFails, "CVodeGetNumNonlinSolvConvFails");
        s.failed_steps = s.error_test_failures + s.convergence_failures;
        s.rhs_evaluations = get(CVodeGetNumRhsEvals, "CVodeGetNumRhsEvals");
        s.newton_iterations = get(CVodeGetNumNonlinSolvIters, "CVodeGetNumNonlinSolvIters");
        if (linear_solver_ != nullptr) {
            s.rhs_evaluations += get(CVodeGetNumLinRhsEvals, "CVodeGetNumLinRhsEvals");
            s.jacobian_setups = get(CVodeGetNumJacEvals, "CVodeGetNumJacEvals");
            s.preconditioner_setups = get(CVodeGetNumPrecEvals, "CVodeGetNumPrecEvals");
            s.preconditioner_solves = get(CVodeGetNumPrecSolves, "CVodeGetNumPrecSolves");
            s.linear_iterations = get(CVodeGetNumLinIters, "CVodeGetNumLinIters");
            s.jacobian_products = get(CVodeGetNumJtimesEvals, "CVodeGetNumJtimesEvals");
        }
    }
};

std::unique_ptr<Integrator> make_cvode_integrator(OdeProblem& problem, const IntegratorOptions& options,
                                                  double t0, const double* y0) {
    return std::make_unique<CvodeIntegrator>(problem, options, t0, y0);
}

}  // namespace

std::vector<IntegratorBackend> cvode_backends() {
    return {{Method::CvodeBdf, true, false, StepControl::Adaptive, make_cvode_integrator},
            {Method::CvodeAdams, true, false, StepControl::Adaptive, make_cvode_integrator}};
}

}  // namespace mesotherm
