#include "mesotherm/model.hpp"

#include <algorithm>
#include <cmath>

#include "mesotherm/error.hpp"
#include "mesotherm/physics/mixing.hpp"
#include "model/model_impl.hpp"

namespace mesotherm {
namespace {

double interaction_range(const ModelOptions& o, const ConservativePotential& potential) {
    double range = potential.cutoff();
    if (o.dissipation_enabled) range = std::max(range, o.dissipation.radius * o.potential.r0);
    if (o.heat.conductivity > 0.0) range = std::max(range, o.heat.radius * o.potential.r0);
    return range;
}

}  // namespace

void ModelOptions::validate() const {
    potential.validate();
    if (dissipation_enabled) dissipation.validate();
    heat.validate();
    require(skin > 0.0 && std::isfinite(skin), "model: skin must be positive, got " + std::to_string(skin));
    for (const GroupCondition& c : conditions) {
        require(!c.group.empty(), "group condition: the group has no name");
        require(c.velocity.allFinite() && c.force.allFinite(),
                "group '" + c.group + "': velocity and force must be finite");
        require(!c.hold_temperature || (std::isfinite(c.temperature) && c.temperature >= 0.0),
                "group '" + c.group + "': held temperature must be finite and non-negative");
    }
}

Model::Impl::Impl(const System& sys, const ModelOptions& opts)
    : system(sys),
      options((opts.validate(), opts)),
      layout{sys.dim(), sys.size()},
      potential(opts.potential, sys.dim()),
      neighbors(interaction_range(opts, potential), opts.skin * opts.potential.r0),
      dissipation_on(opts.dissipation_enabled && (opts.dissipation.eta > 0.0 || opts.dissipation.zeta > 0.0)),
      conduction_on(opts.heat.conductivity > 0.0) {
    system.validate(0.5 * options.potential.r0);
    const int n = system.size(), dim = system.dim();
    held_velocity.assign(n, false);
    held_temperature.assign(n, false);
    held_velocity_value = Matrix::Zero(dim, n);
    held_temperature_value = Vector::Zero(n);
    external_force = Matrix::Zero(dim, n);
    capacity = Vector::Constant(n, options.heat.capacity);
    for (const GroupCondition& c : options.conditions) {
        for (int i : system.group(c.group).members) {
            if (c.hold_velocity) {
                held_velocity[i] = true;
                held_velocity_value.col(i) = c.velocity.head(dim);
            }
            if (c.hold_temperature) {
                held_temperature[i] = true;
                held_temperature_value[i] = c.temperature;
            }
            external_force.col(i) += c.force.head(dim);
        }
    }
    for (int i = 0; i < n; ++i) {
        if (held_velocity[i]) external_force.col(i).setZero();
    }
    neighbors.build(system.box(), system.positions());
}

void Model::Impl::refresh_neighbors(const ConstMatrixRef& x) {
    require(x.allFinite(), "model: a position is not finite");
    neighbors.update(system.box(), x);
}

void Model::Impl::evaluate(const double* y, bool implicit) {
    const ConstMatrixMap x = layout.positions(y);
    const ConstMatrixMap v = layout.velocities(y);
    const ConstVectorMap T = layout.temperatures(y);
    require(v.allFinite() && T.allFinite(), "model: a velocity or temperature is not finite");
    refresh_neighbors(x);
    potential.evaluate(system.box(), neighbors, x, T, terms.potential);
    terms.has_implicit = implicit;
    if (!implicit) return;
    const int n = layout.particles;
    terms.heat_power = Vector::Zero(n);
    if (dissipation_on) {
        terms.weights = dissipation_weights(options.dissipation.weight, terms.potential.particle_energy,
                                            options.potential.V0);
        terms.stencil = build_gradient_stencil(system.box(), x, neighbors, options.dissipation, options.potential.r0);
        terms.dissipation = evaluate_dissipation(options.dissipation, options.heat.heating, terms.stencil, v,
                                                 terms.weights);
        terms.heat_power += terms.dissipation.heating;
    }
    terms.conduction = Vector::Zero(n);
    if (conduction_on) {
        terms.conduction = conduct(options.heat, options.potential.r0, system.box(), x, T, neighbors, held_temperature).heat;
        terms.heat_power += terms.conduction;
    }
    terms.capacity = effective_capacities(options.heat.closure, capacity, terms.potential.energy_gradient_T);
}

Model::Model(const System& system, const ModelOptions& options) : impl_(std::make_unique<Impl>(system, options)) {
    Vector y = initial_state();
    reset_flows(0.0, y.data());
}

Model::~Model() = default;

Vector Model::initial_state() const {
    const Impl& m = *impl_;
    Vector y(m.layout.size());
    m.layout.positions(y.data()) = m.system.positions();
    m.layout.velocities(y.data()) = m.system.velocities();
    m.layout.temperatures(y.data()) = m.system.temperatures();
    for (int i = 0; i < m.layout.particles; ++i) {
        if (m.held_velocity[i]) m.layout.velocities(y.data()).col(i) = m.held_velocity_value.col(i);
        if (m.held_temperature[i]) m.layout.temperatures(y.data())[i] = m.held_temperature_value[i];
    }
    return y;
}

const System& Model::system() const { return impl_->system; }
const ModelOptions& Model::options() const { return impl_->options; }
StateLayout Model::layout() const { return impl_->layout; }
std::int64_t Model::pattern_version() const { return impl_->neighbors.build_count(); }
std::int64_t Model::neighbor_rebuilds() const { return impl_->neighbors.build_count() - 1; }

void Model::rhs(double t, const double* y, double* ydot, RhsPart part) {
    Impl& m = *impl_;
    const bool explicit_terms = part != RhsPart::Implicit;
    const bool implicit_terms = part != RhsPart::Explicit;
    m.evaluate(y, implicit_terms);
    const StateLayout& L = m.layout;
    MatrixMap xdot = L.positions(ydot);
    MatrixMap vdot = L.velocities(ydot);
    VectorMap Tdot = L.temperatures(ydot);
    xdot.setZero();
    vdot.setZero();
    Tdot.setZero();
    const bool kinematics = m.options.implicit_kinematics ? implicit_terms : explicit_terms;
    if (kinematics) xdot = L.velocities(y);
    if (explicit_terms) vdot = m.terms.potential.forces + m.external_force;
    if (implicit_terms) {
        if (m.dissipation_on) vdot += m.terms.dissipation.forces;
        Tdot = m.terms.heat_power.cwiseQuotient(m.terms.capacity);
    }
    for (int i = 0; i < L.particles; ++i) {
        vdot.col(i) = m.held_velocity[i] ? Eigen::VectorXd::Zero(L.dim) : Eigen::VectorXd(vdot.col(i) / m.system.masses()[i]);
        if (m.held_temperature[i]) Tdot[i] = 0.0;
    }
    if (!Eigen::Map<const Eigen::VectorXd>(ydot, L.size()).allFinite()) {
        throw Error("model: the right-hand side is not finite at t = " + std::to_string(t));
    }
}

EnergyParts Model::energy_parts(const double* y) {
    Impl& m = *impl_;
    m.evaluate(y, m.dissipation_on);
    EnergyParts parts;
    const ConstMatrixMap v = m.layout.velocities(y);
    parts.kinetic = 0.5 * (v.colwise().squaredNorm().transpose().cwiseProduct(m.system.masses())).sum();
    parts.potential = m.terms.potential.energy;
    parts.thermal = m.capacity.dot(m.layout.temperatures(y));
    parts.dissipation_rate = m.dissipation_on ? m.terms.dissipation.total : 0.0;
    return parts;
}

double Model::energy(double, const double* y) { return energy_parts(y).total(); }

Matrix Model::total_forces(const double* y) {
    Impl& m = *impl_;
    m.evaluate(y, m.dissipation_on);
    Matrix f = m.terms.potential.forces + m.external_force;
    if (m.dissipation_on) f += m.terms.dissipation.forces;
    return f;
}

ParticleFields Model::particle_fields(const double* y) {
    Impl& m = *impl_;
    m.evaluate(y, true);
    const int n = m.layout.particles;
    ParticleFields fields;
    fields.pair_weight.resize(n);
    const ConstVectorMap T = m.layout.temperatures(y);
    for (int i = 0; i < n; ++i) fields.pair_weight[i] = pair_weight(m.options.potential, T[i]).value;
    fields.potential_energy = m.terms.potential.particle_energy;
    fields.density = m.terms.potential.density;
    fields.heating_power = m.terms.heat_power;
    fields.strain_rate = Vector::Zero(n);
    if (m.dissipation_on) {
        const Matrix S = strain_rates(velocity_gradients(m.terms.stencil, m.layout.velocities(y)), m.layout.dim);
        fields.strain_rate = S.colwise().norm().transpose();
    }
    return fields;
}

FlowRates Model::Impl::flow_rates(const double* y) {
    evaluate(y, true);
    const ConstMatrixMap v = layout.velocities(y);
    FlowRates rates;
    Matrix forces = terms.potential.forces;
    if (dissipation_on) {
        forces += terms.dissipation.forces;
        rates.dissipated = 2.0 * terms.dissipation.total;
    }
    const Vector T_rate = terms.heat_power.cwiseQuotient(terms.capacity);
    for (int i = 0; i < layout.particles; ++i) {
        if (held_velocity[i]) rates.prescribed -= forces.col(i).dot(v.col(i));
        else rates.external += external_force.col(i).dot(v.col(i));
        if (held_temperature[i]) rates.reservoir -= terms.heat_power[i];
        else if (options.heat.closure == HeatClosure::Paper) rates.closure += terms.potential.energy_gradient_T[i] * T_rate[i];
    }
    return rates;
}

void Model::step_accepted(double t, const double* y) {
    Impl& m = *impl_;
    const FlowRates now = m.flow_rates(y);
    const double half_dt = 0.5 * (t - m.last_flow_time);
    m.flows.dissipated += half_dt * (now.dissipated + m.last_rates.dissipated);
    m.flows.reservoir_heat += half_dt * (now.reservoir + m.last_rates.reservoir);
    m.flows.prescribed_work += half_dt * (now.prescribed + m.last_rates.prescribed);
    m.flows.external_work += half_dt * (now.external + m.last_rates.external);
    m.flows.closure_defect += half_dt * (now.closure + m.last_rates.closure);
    m.last_rates = now;
    m.last_flow_time = t;
}

const EnergyFlows& Model::flows() const { return impl_->flows; }

void Model::restore_flows(const EnergyFlows& flows) { impl_->flows = flows; }

void Model::reset_flows(double t, const double* y) {
    impl_->flows = EnergyFlows{};
    impl_->last_rates = impl_->flow_rates(y);
    impl_->last_flow_time = t;
}

}  // namespace mesotherm
