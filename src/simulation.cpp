#include "mesotherm/simulation.hpp"

#include "mesotherm/error.hpp"

namespace mesotherm {

struct Simulation::Impl {
    Impl(const System& system, const ModelOptions& model_options, const IntegratorOptions& options, double t0)
        : model(system, model_options), options(options) {
        const Vector y0 = model.initial_state();
        model.reset_flows(t0, y0.data());
        integrator = Integrator::create(model, options, t0, y0.data());
    }
    Model model;
    IntegratorOptions options;
    std::unique_ptr<Integrator> integrator;
};

Simulation::Simulation(const System& system, const ModelOptions& model, const IntegratorOptions& integrator, double t0)
    : impl_(std::make_unique<Impl>(system, model, integrator, t0)) {}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::advance_to(double t) {
    require(t >= impl_->integrator->time(), "simulation: cannot advance backwards to t = " + std::to_string(t) +
                                                " from t = " + std::to_string(impl_->integrator->time()));
    impl_->integrator->advance_to(t);
}

void Simulation::step() { impl_->integrator->step(); }
double Simulation::time() const { return impl_->integrator->time(); }
const double* Simulation::state() const { return impl_->integrator->state(); }
StateLayout Simulation::layout() const { return impl_->model.layout(); }
Matrix Simulation::positions() const { return layout().positions(state()); }
Matrix Simulation::velocities() const { return layout().velocities(state()); }
Vector Simulation::temperatures() const { return layout().temperatures(state()); }
EnergyParts Simulation::energy() { return impl_->model.energy_parts(state(), time()); }
const EnergyFlows& Simulation::flows() const { return impl_->model.flows(); }
IntegratorStats Simulation::stats() const { return impl_->integrator->stats(); }
Model& Simulation::model() { return impl_->model; }
const Model& Simulation::model() const { return impl_->model; }
Integrator& Simulation::integrator() { return *impl_->integrator; }
const IntegratorOptions& Simulation::integrator_options() const { return impl_->options; }

void Simulation::restart(double t, const double* y, const EnergyFlows& flows) {
    impl_->model.reset_flows(t, y);
    impl_->model.restore_flows(flows);
    impl_->integrator->reset(t, y);
}

}  // namespace mesotherm
