#include "mesotherm/simulation.hpp"

#include <numeric>

#include "mesotherm/error.hpp"
#include "mesotherm/parallel/communicator.hpp"
#include "mesotherm/parallel/distributed_model.hpp"

namespace mesotherm {

struct Simulation::Impl {
    Impl(const System& system, const ModelOptions& model_options, const IntegratorOptions& options, double t0,
         const Communicator* communicator)
        : options(options) {
        Vector y0;
        if (communicator != nullptr && communicator->size() > 1) {
            distributed = std::make_unique<DistributedModel>(system, model_options, *communicator);
            y0 = distributed->initial_state();
            distributed->reset_flows(t0, y0.data());
            problem = distributed.get();
        } else {
            model = std::make_unique<Model>(system, model_options);
            y0 = model->initial_state();
            model->reset_flows(t0, y0.data());
            problem = model.get();
        }
        integrator = Integrator::create(*problem, options, t0, y0.data());
    }
    std::unique_ptr<Model> model;
    std::unique_ptr<DistributedModel> distributed;
    OdeProblem* problem = nullptr;
    IntegratorOptions options;
    std::unique_ptr<Integrator> integrator;
};

Simulation::Simulation(const System& system, const ModelOptions& model, const IntegratorOptions& integrator, double t0,
                       const Communicator* communicator)
    : impl_(std::make_unique<Impl>(system, model, integrator, t0, communicator)) {}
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
StateLayout Simulation::layout() const { return impl_->problem->layout(); }
Matrix Simulation::positions() const { return layout().positions(state()); }
Matrix Simulation::velocities() const { return layout().velocities(state()); }
Vector Simulation::temperatures() const { return layout().temperatures(state()); }

EnergyParts Simulation::energy() {
    if (impl_->distributed) return impl_->distributed->energy_parts(state(), time());
    return impl_->model->energy_parts(state(), time());
}

EnergyFlows Simulation::flows() const {
    if (impl_->distributed) return impl_->distributed->flows();
    return impl_->model->flows();
}

IntegratorStats Simulation::stats() const { return impl_->integrator->stats(); }

Model& Simulation::model() {
    require(impl_->model != nullptr, "Simulation::model(): a distributed simulation has no one model; each process "
                                     "holds its part (use problem(), gathered_state(), gathered_fields())");
    return *impl_->model;
}

const Model& Simulation::model() const { return const_cast<Simulation&>(*this).model(); }
OdeProblem& Simulation::problem() { return *impl_->problem; }
Integrator& Simulation::integrator() { return *impl_->integrator; }
const IntegratorOptions& Simulation::integrator_options() const { return impl_->options; }

bool Simulation::distributed() const { return impl_->distributed != nullptr; }
const Communicator* Simulation::communicator() const { return impl_->problem->communicator(); }
bool Simulation::is_root() const { return !distributed() || communicator()->is_root(); }

const System& Simulation::system() const {
    return impl_->distributed ? impl_->distributed->system() : impl_->model->system();
}

std::vector<int> Simulation::particle_ids() const {
    if (impl_->distributed) return impl_->distributed->owned_ids();
    std::vector<int> ids(impl_->model->system().size());
    std::iota(ids.begin(), ids.end(), 0);
    return ids;
}

Vector Simulation::gathered_state(const double* y) const {
    if (y == nullptr) y = state();
    if (impl_->distributed) return impl_->distributed->gather(y);
    return Eigen::Map<const Vector>(y, layout().size());
}

ParticleFields Simulation::gathered_fields() {
    if (impl_->distributed) return impl_->distributed->particle_fields(state(), time());
    return impl_->model->particle_fields(state(), time());
}

Matrix Simulation::gathered_forces() {
    if (impl_->distributed) return impl_->distributed->total_forces(state(), time());
    return impl_->model->total_forces(state(), time());
}

void Simulation::restart(double t, const double* y, const EnergyFlows& flows) {
    if (impl_->distributed) {
        impl_->distributed->reset_flows(t, y);
        impl_->distributed->restore_flows(flows);
    } else {
        impl_->model->reset_flows(t, y);
        impl_->model->restore_flows(flows);
    }
    impl_->integrator->reset(t, y);
}

}  // namespace mesotherm
