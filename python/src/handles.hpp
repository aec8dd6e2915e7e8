#pragma once
// What the Python Model and Simulation objects hold.
//
// mesotherm::Simulation offers no hook between internal steps, so the binding composes the
// same parts itself (Model, Integrator::create, the flow reset; exactly Simulation::Impl)
// with the integrator bound to a forwarding problem whose step_accepted() lets Python check
// for Ctrl-C. Results are those of mesotherm::Simulation, bit for bit.
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <memory>

#include "mesotherm/integrator.hpp"
#include "mesotherm/model.hpp"

namespace mesotherm::python {

namespace py = pybind11;

/// Raises mesotherm.Error when @p busy is set: the object is advancing in another thread.
void require_idle(const std::atomic<bool>& busy, const char* what);

/// A Model, owned (mesotherm.Model(system, options)) or borrowed from a Simulation.
struct ModelHandle {
    std::unique_ptr<Model> owned;           ///< set for a free-standing model
    Model* model = nullptr;                 ///< the model used
    const std::atomic<bool>* busy = nullptr;///< the owning simulation's flag, if any

    Model& get() const {
        if (busy) require_idle(*busy, "Model");
        return *model;
    }
};

/// Forwards every call to a Model; after each accepted step it checks (at most every 50 ms,
/// holding the GIL briefly) whether Python has a pending signal such as Ctrl-C, and if so
/// throws py::error_already_set out of the integrator's advance (step_accepted is called by
/// the back ends after each accepted step, from C++, not from inside SUNDIALS).
class InterruptibleProblem final : public OdeProblem {
public:
    explicit InterruptibleProblem(Model& model) : model_(model) {}

    /// Checks for signals during the next advances iff @p on (only the main thread sees them).
    void watch_signals(bool on) {
        watching_ = on;
        last_check_ = std::chrono::steady_clock::now();
    }
    /// Time of the last accepted step.
    double last_accepted_time() const { return last_accepted_; }
    void set_last_accepted_time(double t) { last_accepted_ = t; }

    StateLayout layout() const override { return model_.layout(); }
    void rhs(double t, const double* y, double* ydot, RhsPart part) override { model_.rhs(t, y, ydot, part); }
    void jacobian(double t, const double* y, RhsPart part, CsrMatrix& jac) override {
        model_.jacobian(t, y, part, jac);
    }
    void jacobian_times_vector(double t, const double* y, const double* v, double* jv, RhsPart part) override {
        model_.jacobian_times_vector(t, y, v, jv, part);
    }
    std::int64_t pattern_version() const override { return model_.pattern_version(); }
    const CsrMatrix* jacobian_pattern() override { return model_.jacobian_pattern(); }
    void jacobian_values(double t, const double* y, RhsPart part, double* values) override {
        model_.jacobian_values(t, y, part, values);
    }
    void preconditioner_setup(double t, const double* y, double gamma, RhsPart part) override {
        model_.preconditioner_setup(t, y, gamma, part);
    }
    bool preconditioner_rescale(double gamma, RhsPart part) override {
        return model_.preconditioner_rescale(gamma, part);
    }
    void preconditioner_solve(const double* r, double* z) override { model_.preconditioner_solve(r, z); }
    void step_accepted(double t, const double* y) override;
    double energy(double t, const double* y) override { return model_.energy(t, y); }
    std::int64_t neighbor_rebuilds() const override { return model_.neighbor_rebuilds(); }
    std::int64_t refused_states() const override { return model_.refused_states(); }
    std::int64_t trial_rebuilds() const override { return model_.trial_rebuilds(); }
    std::int64_t model_evaluations() const override { return model_.model_evaluations(); }
    bool conservative_dynamics() const override { return model_.conservative_dynamics(); }

private:
    Model& model_;
    bool watching_ = false;
    double last_accepted_ = 0.0;
    std::chrono::steady_clock::time_point last_check_{};
};

/// The state behind a Python Simulation.
struct SimulationHandle {
    SimulationHandle(const System& system, const ModelOptions& model_options, const IntegratorOptions& options,
                     double t0);

    /// Integrates to @p t with the GIL released; Ctrl-C stops it after the current step
    /// (time() is then that step's end) and raises KeyboardInterrupt.
    void advance_to(double t);
    /// One internal step with the GIL released.
    void step();
    /// Replaces the state and restarts the integrator (as Simulation::restart).
    void restart(double t, const double* y, const EnergyFlows& flows);

    const Integrator& integrator() const {
        require_idle(busy, "Simulation");
        return *integrator_;
    }
    Model& model() {
        require_idle(busy, "Simulation");
        return *model_;
    }

    std::unique_ptr<Model> model_;
    std::unique_ptr<InterruptibleProblem> problem_;
    IntegratorOptions options;
    std::unique_ptr<Integrator> integrator_;
    std::atomic<bool> busy{false};
};

}  // namespace mesotherm::python
