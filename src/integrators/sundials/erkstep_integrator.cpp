// ARKODE ERKStep back end: adaptive (or, with options.dt > 0, fixed-step) explicit
// Runge-Kutta of ARKODE's default order (4) on the full f.

#include <cmath>
#include <cstdlib>
#include <memory>

#include <arkode/arkode_erkstep.h>

#include "integrators/backends.hpp"
#include "integrators/sundials/sundials_integrator.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

class ErkstepIntegrator final : public SundialsIntegrator {
public:
    ErkstepIntegrator(OdeProblem& problem, const IntegratorOptions& options, double t0, const double* y0)
        : SundialsIntegrator(problem, options, t0, y0) {
        solver_memory_ = ERKStepCreate(rhs_full_trampoline, t0, y_, context_);
        if (solver_memory_ == nullptr) throw Error("ERKStepCreate failed");
        solver_free_ = ERKStepFree;
        check(ERKStepSetErrHandlerFn(solver_memory_, error_handler_trampoline, &callbacks_), "ERKStepSetErrHandlerFn");
        check(ERKStepSetUserData(solver_memory_, &callbacks_), "ERKStepSetUserData");
        check(ERKStepSVtolerances(solver_memory_, options.rtol, absolute_tolerances()), "ERKStepSVtolerances");
        if (options.initial_step > 0.0) check(ERKStepSetInitStep(solver_memory_, options.initial_step), "ERKStepSetInitStep");
        if (options.max_step > 0.0) check(ERKStepSetMaxStep(solver_memory_, options.max_step), "ERKStepSetMaxStep");
        if (options.dt > 0.0) {
            check(ERKStepSetFixedStep(solver_memory_, options.dt), "ERKStepSetFixedStep");
            description_ += " (fixed step)";
        }
        check(ERKStepSetMaxNumSteps(solver_memory_, options.max_steps), "ERKStepSetMaxNumSteps");
    }


private:
    int evolve_one_step(double t_out, double& t_reached) override {
        return ERKStepEvolve(solver_memory_, t_out, y_, &t_reached, ARK_ONE_STEP);
    }
    void set_stop_time(double t_stop) override { check(ERKStepSetStopTime(solver_memory_, t_stop), "ERKStepSetStopTime"); }
    void interpolate(double t, N_Vector out) override { check(ERKStepGetDky(solver_memory_, t, 0, out), "ERKStepGetDky"); }
    void reinitialize(double t) override {
        check(ERKStepReInit(solver_memory_, rhs_full_trampoline, t, y_), "ERKStepReInit");
    }
    double solver_time() const override {
        double t = 0.0;
        // Only used in messages: a failure here must not hide the error being reported.
        if (ERKStepGetCurrentTime(solver_memory_, &t) != 0) return std::nan("");
        return t;
    }
    std::string flag_name(int flag) const override { return take_sundials_string(ERKStepGetReturnFlagName(flag)); }
    int too_much_work_flag() const override { return ARK_TOO_MUCH_WORK; }

    void collect_solver_stats(IntegratorStats& s) const override {
        s.steps = sundials_counter(solver_memory_, ERKStepGetNumSteps, "ERKStepGetNumSteps");
        s.error_test_failures = sundials_counter(solver_memory_, ERKStepGetNumErrTestFails, "ERKStepGetNumErrTestFails");
        s.failed_steps = s.error_test_failures;
        s.rhs_evaluations = sundials_counter(solver_memory_, ERKStepGetNumRhsEvals, "ERKStepGetNumRhsEvals");
    }
};

std::unique_ptr<Integrator> make_erkstep_integrator(OdeProblem& problem, const IntegratorOptions& options,
                                                    double t0, const double* y0) {
    return std::make_unique<ErkstepIntegrator>(problem, options, t0, y0);
}

}  // namespace

std::vector<IntegratorBackend> erkstep_backends() {
    return {{Method::ArkodeErk, false, false, StepControl::AdaptiveOrFixed, make_erkstep_integrator}};
}

}  // namespace mesotherm
