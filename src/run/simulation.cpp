#include "mesotherm/simulation.hpp"

#include <algorithm>

#include "mesotherm/error.hpp"
#include "mesotherm/parallel/communicator.hpp"

namespace mesotherm {
namespace {

/// @p earlier (the integrators replaced since the last restart) plus @p current. The problem's
/// counters (rebuilds, refusals, its own evaluations) count over the model's life already.
IntegratorStats add_integrations(const IntegratorStats& earlier, IntegratorStats current) {
    current.steps += earlier.steps;
    current.failed_steps += earlier.failed_steps;
    current.error_test_failures += earlier.error_test_failures;
    current.convergence_failures += earlier.convergence_failures;
    current.rhs_evaluations += earlier.rhs_evaluations;
    current.jacobian_setups += earlier.jacobian_setups;
    current.preconditioner_setups += earlier.preconditioner_setups;
    current.preconditioner_rescales += earlier.preconditioner_rescales;
    current.preconditioner_solves += earlier.preconditioner_solves;
    current.newton_iterations += earlier.newton_iterations;
    current.linear_iterations += earlier.linear_iterations;
    current.jacobian_products += earlier.jacobian_products;
    current.klu_symbolic_analyses += earlier.klu_symbolic_analyses;
    current.rhs_seconds += earlier.rhs_seconds;
    current.jacobian_seconds += earlier.jacobian_seconds;
    current.linear_solve_seconds += earlier.linear_solve_seconds;
    current.jacobian_product_seconds += earlier.jacobian_product_seconds;
    current.preconditioner_solve_seconds += earlier.preconditioner_solve_seconds;
    current.total_seconds += earlier.total_seconds;
    return current;
}

}  // namespace

struct Simulation::Impl {
    Impl(const System& system, const ModelOptions& model_options, const IntegratorOptions& options, double t0,
         const Communicator* communicator)
        : options(options), model(make_particle_model(system, model_options, communicator)),
          rate_jumps(model_options.rate_jumps()) {
        const Vector y0 = model->initial_state();
        model->reset_flows(t0, y0.data());
        integrator = Integrator::create(*model, options, t0, y0.data());
    }

    /// A fresh integrator at (t, y), with the watches of the one it replaces. It estimates its
    /// first step afresh: starting order 1 with the last step taken measured worse (more
    /// error-test failures; docs/scaling.md).
    void start_integrator(double t, const double* y) {
        earlier = add_integrations(earlier, integrator->stats());
        integrator = Integrator::create(*model, options, t, y);
        integrator->set_stop_flag(integrator_stop_flag());
        integrator->set_step_check(step_check);
    }
    /// The flag the integrator watches within steps: none when the model cannot stop alone
    /// (its processes agree on a stop between advances instead).
    const std::atomic<bool>* integrator_stop_flag() const {
        return model->stops_within_steps() ? stop_flag : nullptr;
    }

    IntegratorOptions options;
    std::unique_ptr<ParticleModel> model;
    std::vector<double> rate_jumps;  // ModelOptions::rate_jumps(): where advance_to() restarts
    std::unique_ptr<Integrator> integrator;
    IntegratorStats earlier;  // of the integrators replaced by migrations since the last restart
    const std::atomic<bool>* stop_flag = nullptr;
    StepCheck step_check;
};

Simulation::Simulation(const System& system, const ModelOptions& model, const IntegratorOptions& integrator, double t0,
                       const Communicator* communicator)
    : impl_(std::make_unique<Impl>(system, model, integrator, t0, communicator)) {}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::advance_to(double t) {
    Impl& m = *impl_;
    require(t >= m.integrator->time(), "simulation: cannot advance backwards to t = " + std::to_string(t) +
                                           " from t = " + std::to_string(m.integrator->time()));
    // Every process takes part, flag or none, so that a flag set on some processes only still
    // stops all of them at the same advance.
    const bool stop_here = m.stop_flag != nullptr && m.stop_flag->load();
    if (m.model->any_process(stop_here))
        throw StopRequested("simulation: stopped on request at t = " + std::to_string(time()));
    // A held schedule's rate jumps at its knots: stop there and start afresh, so no step spans
    // the jump (its error would stay in the held values). A fixed-step method steps through.
    if (m.options.stop_at_output && m.options.method != Method::Verlet && !m.rate_jumps.empty()) {
        // The end of the schedule segment that starts at @p from, or t.
        const auto segment_end = [&](double from) {
            const auto next = std::upper_bound(m.rate_jumps.begin(), m.rate_jumps.end(), from);
            return next == m.rate_jumps.end() ? t : std::min(t, *next);
        };
        m.model->set_schedule_interval(time(), segment_end(time()));
        while (segment_end(time()) < t) {
            const double knot = segment_end(time());
            m.integrator->advance_to(knot);
            m.model->set_schedule_interval(knot, segment_end(knot));
            m.start_integrator(knot, state());  // its first evaluation sees the new segment
        }
    }
    m.integrator->advance_to(t);
    if (m.model->rebalance_due(state())) {
        const double now = time();
        const Vector y = m.model->rebalance(now, state());
        m.start_integrator(now, y.data());
    }
}

void Simulation::step() { impl_->integrator->step(); }
double Simulation::time() const { return impl_->integrator->time(); }
const double* Simulation::state() const { return impl_->integrator->state(); }
StateLayout Simulation::layout() const { return impl_->model->layout(); }
Matrix Simulation::positions() const { return layout().positions(state()); }
Matrix Simulation::velocities() const { return layout().velocities(state()); }
Vector Simulation::temperatures() const { return layout().temperatures(state()); }

EnergyParts Simulation::energy() { return impl_->model->energy_parts(state(), time()); }
EnergyFlows Simulation::flows() const { return impl_->model->flows(); }
IntegratorStats Simulation::stats() const { return add_integrations(impl_->earlier, impl_->integrator->stats()); }

ParticleModel& Simulation::model() { return *impl_->model; }
const ParticleModel& Simulation::model() const { return *impl_->model; }
OdeProblem& Simulation::problem() { return *impl_->model; }
Integrator& Simulation::integrator() { return *impl_->integrator; }
const IntegratorOptions& Simulation::integrator_options() const { return impl_->options; }

void Simulation::set_stop_flag(const std::atomic<bool>* flag) {
    impl_->stop_flag = flag;
    impl_->model->set_stop_flag(flag);  // a stop abandons a long evaluation instead of waiting for it
    impl_->integrator->set_stop_flag(impl_->integrator_stop_flag());
}

void Simulation::set_step_check(StepCheck check) {
    impl_->step_check = std::move(check);
    impl_->integrator->set_step_check(impl_->step_check);
}

std::int64_t Simulation::rebalances() const { return impl_->model->rebalances(); }

const Communicator* Simulation::communicator() const { return impl_->model->communicator(); }
int Simulation::processes() const { return communicator() != nullptr ? communicator()->size() : 1; }
bool Simulation::is_root() const { return impl_->model->is_root(); }
const System& Simulation::system() const { return impl_->model->system(); }
std::vector<int> Simulation::particle_ids() const { return impl_->model->particle_ids(); }

Vector Simulation::gathered_state(const double* y) const { return impl_->model->gather(y != nullptr ? y : state()); }
ParticleFields Simulation::gathered_fields() { return impl_->model->particle_fields(state(), time()); }
Matrix Simulation::gathered_forces() { return impl_->model->total_forces(state(), time()); }

void Simulation::restart(double t, const double* y, const EnergyFlows& flows) {
    impl_->model->reset_flows(t, y);
    impl_->model->restore_flows(flows);
    impl_->integrator->reset(t, y);
    impl_->earlier = {};
}

}  // namespace mesotherm
