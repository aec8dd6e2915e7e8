#include "mesotherm/model.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include <fmt/format.h>

#include "mesotherm/error.hpp"
#include "mesotherm/physics/mixing.hpp"
#include "mesotherm/physics/velocity_gradient.hpp"
#include "model/model_impl.hpp"
#include "model/particle_materials.hpp"

namespace mesotherm {
namespace {

int index_of(RhsPart part) { return static_cast<int>(part); }

/// The largest range of the built-in terms (the list must exist before any term is added).
double builtin_range(const ModelOptions& o) {
    double range = std::max(o.potential.pair_cutoff, o.potential.kernel_radius) * o.potential.r0;
    if (o.dissipation_enabled) range = std::max(range, o.dissipation.radius * o.potential.r0);
    if (o.conducts()) range = std::max(range, o.heat.radius * o.potential.r0);
    return range;
}

}  // namespace

void OutputBuffers::reset(int dim, int particles) {
    if (force.rows() != dim || force.cols() != particles) {
        force.resize(dim, particles);
        position_rate.resize(dim, particles);
        heat.resize(particles);
        gradient.resize(particles);
    }
    force.setZero();
    position_rate.setZero();
    heat.setZero();
    gradient.setZero();
    potential_energy = 0.0;
    dissipation_rate = 0.0;
}

void ModelOptions::validate() const {
    potential.validate();
    if (dissipation_enabled) dissipation.validate();
    heat.validate();
    require(skin > 0.0 && std::isfinite(skin), "model: skin must be positive, got " + std::to_string(skin));
    require(amg_cycles >= 1, "model: amg_cycles must be >= 1, got " + std::to_string(amg_cycles));
    require(rebalance_ghost_growth == 0.0 || (std::isfinite(rebalance_ghost_growth) && rebalance_ghost_growth > 1.0),
            "model: rebalance_ghost_growth must be 0 (never) or above 1, got " + std::to_string(rebalance_ghost_growth));
    require(std::isfinite(compact_block_radius) && compact_block_radius >= 1.0,
            "model: compact_block_radius must be >= 1 (units of r0), got " + std::to_string(compact_block_radius));
    require(gravity.allFinite(), "model: gravity must be finite");
    for (const WallParams& wall : walls) wall.validate();
    for (std::size_t k = 0; k < materials.size(); ++k) {
        const MaterialAssignment& m = materials[k];
        m.material.validate();
        require(!m.group.empty(), "material '" + m.material.name + "': no group names its particles");
        for (std::size_t other = 0; other < k; ++other)
            require(materials[other].group != m.group,
                    "materials '" + materials[other].material.name + "' and '" + m.material.name + "' name one group '" +
                        m.group + "'");
        require(potential.mixing == MixingMode::FirstOrder ||
                    (m.material.Tm == potential.Tm && m.material.width == potential.width),
                "material '" + m.material.name + "': a Tm or width of its own needs potential.mixing = \"first-order\"");
    }
    for (const GroupCondition& c : conditions) {
        require(!c.group.empty(), "group condition: the group has no name");
        const std::string name = "group '" + c.group + "'";
        require(c.velocity.allFinite() && c.force.allFinite(), name + ": velocity and force must be finite");
        require(!c.hold_temperature || (std::isfinite(c.temperature) && c.temperature >= 0.0),
                name + ": held temperature must be finite and non-negative");
        c.velocity_schedule.validate(name + ": velocity schedule");
        c.temperature_schedule.validate(name + ": temperature schedule");
        c.force_schedule.validate(name + ": force schedule");
        for (double T : c.temperature_schedule.values)
            require(T >= 0.0, name + ": a scheduled temperature is negative");
        require(c.velocity_schedule.empty() || c.hold_velocity, name + ": a velocity schedule needs hold_velocity");
        require(c.temperature_schedule.empty() || c.hold_temperature,
                name + ": a temperature schedule needs hold_temperature");
        require(!c.hold_velocity || c.hold_axes[0] || c.hold_axes[1] || c.hold_axes[2],
                name + ": hold_velocity holds no axis");
        require(!c.rigid || c.rigid_on(0) || c.rigid_on(1) || c.rigid_on(2),
                name + ": rigid on no axis (every rigid axis is held by hold_axes)");
    }
}

Material ModelOptions::default_material() const {
    return {"default", potential.Tm, potential.width, dissipation.eta, dissipation.zeta, heat.capacity, heat.conductivity};
}

bool ModelOptions::dissipates() const {
    if (!dissipation_enabled) return false;
    bool any = dissipation.eta > 0.0 || dissipation.zeta > 0.0;
    for (const MaterialAssignment& m : materials) any = any || m.material.eta > 0.0 || m.material.zeta > 0.0;
    return any;
}

bool ModelOptions::conducts() const {
    bool any = heat.conductivity > 0.0;
    for (const MaterialAssignment& m : materials) any = any || m.material.conductivity > 0.0;
    return any;
}

std::vector<double> ModelOptions::rate_jumps() const {
    std::vector<double> times;
    for (const GroupCondition& c : conditions) {
        if (c.hold_velocity) times.insert(times.end(), c.velocity_schedule.times.begin(), c.velocity_schedule.times.end());
        if (c.hold_temperature)
            times.insert(times.end(), c.temperature_schedule.times.begin(), c.temperature_schedule.times.end());
    }
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    return times;
}

Model::Impl::Impl(const System& sys, const ModelOptions& opts, const std::vector<TermFactory>& host_terms,
                  std::vector<int> ids)
    : system(sys),
      options((opts.validate(), opts)),
      layout{sys.dim(), sys.size()},
      particle_ids(std::move(ids)),
      neighbors(builtin_range(opts), opts.skin * opts.potential.r0) {
    system.validate(0.5 * options.potential.r0);
    const int n = system.size(), dim = system.dim();
    if (particle_ids.empty()) {
        particle_ids.resize(std::size_t(n));
        std::iota(particle_ids.begin(), particle_ids.end(), 0);
    }
    require(particle_ids.size() == std::size_t(n), "model: one particle id per particle");
    owned = n;
    velocity_holder.assign(std::size_t(n) * dim, -1);
    temperature_holder.assign(std::size_t(n), -1);
    capacity = assign_particle_materials(system, options);
    for (std::size_t k = 0; k < options.conditions.size(); ++k) {
        const GroupCondition& c = options.conditions[k];
        for (int i : system.group(c.group).members) {
            for (int axis = 0; axis < dim; ++axis)
                if (c.hold_velocity && c.hold_axes[std::size_t(axis)])
                    velocity_holder[std::size_t(i) * dim + axis] = static_cast<int>(k);
            if (c.hold_temperature) temperature_holder[std::size_t(i)] = static_cast<int>(k);
        }
    }
    rigid = RigidBodies(system, options.conditions, velocity_holder);
    // The built-in terms, then the host's; evaluation follows this order.
    for (const TermFactory& factory : builtin_term_factories())
        if (std::unique_ptr<Term> term = build_term(factory)) register_term(std::move(term));
    for (const TermFactory& factory : host_terms)
        if (std::unique_ptr<Term> term = build_term(factory)) register_term(std::move(term));
    if (range > neighbors.cutoff()) neighbors = NeighborList(range, options.skin * options.potential.r0);
    neighbors.build(system.box(), system.positions());
    plan_evaluation();
}

std::unique_ptr<Term> Model::Impl::build_term(const TermFactory& factory) const {
    require(static_cast<bool>(factory), "model: add_term needs a term factory");
    return factory(TermContext{system, options, particle_ids, terms});
}

void Model::Impl::register_term(std::unique_ptr<Term> term) {
    require(term != nullptr, "model: add_term needs a term");
    const double needed = term->range();
    require(std::isfinite(needed) && needed >= 0.0, "model: a term's range must be finite and non-negative");
    terms.push_back(std::move(term));
    range = std::max(range, needed);
}

void Model::Impl::add_term(std::unique_ptr<Term> term) {
    register_term(std::move(term));
    if (range > neighbors.cutoff()) neighbors = NeighborList(range, options.skin * options.potential.r0);
    neighbors.build(system.box(), system.positions());
    displacement_at_last_step = 0.0;
    evaluated_part = -1;
    last_full.valid = false;
    accepted.valid = false;
    jacobian_part = -1;
    plan_evaluation();
}

void Model::Impl::plan_evaluation() {
    const bool consistent = options.heat.closure == HeatClosure::Consistent;
    velocity_feeds_only_kinematics = true;
    for (const auto& term : terms) {
        if (!term->depends_on_velocity()) continue;
        const TermParts p = term->parts();
        const bool only_position_rate =
            p.force == SplitPart::None && p.heat == SplitPart::None && !p.temperature_gradient;
        velocity_feeds_only_kinematics = velocity_feeds_only_kinematics && only_position_rate;
    }
    for (RhsPart part : {RhsPart::Full, RhsPart::Explicit, RhsPart::Implicit}) {
        bool heat = false;
        for (const auto& term : terms) heat = heat || belongs_to(term->parts().heat, part);
        heat_in_part[index_of(part)] = heat;
        std::vector<char>& needed = evaluated_for[index_of(part)];
        needed.assign(terms.size(), 0);
        for (std::size_t k = terms.size(); k-- > 0;) {
            const TermParts p = terms[k]->parts();
            needed[k] = needed[k] || part == RhsPart::Full || belongs_to(p.force, part) || belongs_to(p.heat, part) ||
                        belongs_to(p.position_rate, part) || (consistent && heat && p.temperature_gradient);
            if (!needed[k]) continue;
            for (std::size_t m = 0; m < k; ++m)
                if (terms[k]->reads(*terms[m])) needed[m] = 1;
        }
    }
}

TermState Model::Impl::state_at(double t, const double* y) const {
    return TermState{t,
                     system.box(),
                     layout.positions(y),
                     layout.velocities(y),
                     layout.temperatures(y),
                     neighbors,
                     geometry.view(),
                     owned};
}

TermOutputs Model::Impl::outputs_for(const Term& term, RhsPart part, OutputBuffers& target) {
    const TermParts p = term.parts();
    auto pick = [&](SplitPart output) -> OutputBuffers& { return belongs_to(output, part) ? target : discard; };
    OutputBuffers& force = pick(p.force);
    OutputBuffers& heat = pick(p.heat);
    OutputBuffers& position = pick(p.position_rate);
    return TermOutputs{MatrixMap(force.force.data(), layout.dim, layout.particles),
                       VectorMap(heat.heat.data(), layout.particles),
                       VectorMap(target.gradient.data(), layout.particles),
                       MatrixMap(position.position_rate.data(), layout.dim, layout.particles)};
}

bool Model::Impl::same_block(const double* y, Block block) const {
    const std::int64_t offset = layout.offset(block);
    return std::memcmp(evaluated_state.data() + offset, y + offset, sizeof(double) * layout.block_size(block)) == 0;
}

void Model::Impl::evaluate(double t, const double* y, RhsPart part, bool may_stop) {
    const std::size_t size = static_cast<std::size_t>(layout.size());
    const bool same_point = evaluated_part == index_of(part) && evaluated_time == t &&
                            evaluated_build == neighbors.build_count() && same_block(y, Block::Position) &&
                            same_block(y, Block::Temperature);
    if (same_point && same_block(y, Block::Velocity)) return;
    if (same_point && velocity_feeds_only_kinematics) {
        // Only x' = v changed (velocity Verlet asks for the flows at its corrected velocities).
        refresh_velocity_terms(t, y, part);
        return;
    }
    evaluated_part = -1;  // until this evaluation completes
    const ConstMatrixMap x = layout.positions(y);
    require(Eigen::Map<const Vector>(y, layout.size()).allFinite(), "model: a position, velocity or temperature is not finite");
    const double moved = neighbors.max_displacement(system.box(), x);
    if (!(moved <= 0.5 * neighbors.skin())) {
        // The list no longer holds every pair within range here. Every valid list gives the same
        // sums (entries are sorted by neighbour, and only pairs within range count), so one rebuilt
        // at the trial state serves it as well: the step is not cut. A particle that moved more than
        // an interaction range within one step means a step far too large: refuse that.
        if (!(moved <= range)) {
            ++counters.skin_violations;
            throw StepTooLarge("model: the trial state moved a particle " + std::to_string(moved) +
                               " since the neighbour list was built, more than an interaction range (" +
                               std::to_string(range) + "): the step must be smaller");
        }
        neighbors.build(system.box(), x);
        displacement_at_last_step = 0.0;
        ++counters.trial_rebuilds;
    }
    geometry.build(system.box(), neighbors, x, range);
    outputs.reset(layout.dim, layout.particles);
    discard.reset(layout.dim, layout.particles);
    const TermState state = state_at(t, y);
    const std::vector<char>& needed = evaluated_for[index_of(part)];
    for (std::size_t k = 0; k < terms.size(); ++k) {
        if (!needed[k]) continue;
        if (may_stop) throw_if_stop_requested();
        TermOutputs out = outputs_for(*terms[k], part, outputs);
        terms[k]->evaluate(state, out);
        outputs.potential_energy += out.potential_energy;
        outputs.dissipation_rate += out.dissipation_rate;
    }
    update_capacities();
    ++counters.evaluations;
    evaluated_state.assign(y, y + size);
    evaluated_time = t;
    evaluated_build = neighbors.build_count();
    evaluated_part = index_of(part);
    last_full = {part == RhsPart::Full, outputs.potential_energy, outputs.dissipation_rate};
}

bool Model::Impl::at_accepted_step(double t, const double* y) const {
    return accepted.valid && accepted_time == t && accepted_build == neighbors.build_count() &&
           std::memcmp(accepted_state.data(), y, sizeof(double) * accepted_state.size()) == 0;
}

bool Model::Impl::at_last_full_evaluation(double t, const double* y) const {
    return last_full.valid && evaluated_time == t && evaluated_build == neighbors.build_count() &&
           same_block(y, Block::Position) && same_block(y, Block::Velocity) && same_block(y, Block::Temperature);
}

void Model::Impl::refresh_velocity_terms(double t, const double* y, RhsPart part) {
    evaluated_part = -1;
    outputs.position_rate.setZero();
    discard.position_rate.setZero();
    const TermState state = state_at(t, y);
    const std::vector<char>& needed = evaluated_for[index_of(part)];
    for (std::size_t k = 0; k < terms.size(); ++k) {
        if (!needed[k] || !terms[k]->depends_on_velocity()) continue;
        TermOutputs out = outputs_for(*terms[k], part, outputs);
        terms[k]->evaluate(state, out);
    }
    const std::int64_t v0 = layout.offset(Block::Velocity);
    std::copy(y + v0, y + v0 + layout.block_size(Block::Velocity), evaluated_state.begin() + v0);
    evaluated_part = index_of(part);
}

void Model::Impl::update_capacities() {
    if (effective_capacity.size() != layout.particles) effective_capacity.resize(layout.particles);
    const bool consistent = options.heat.closure == HeatClosure::Consistent;
    for (int i = 0; i < layout.particles; ++i) {
        const double c = consistent ? capacity[i] + outputs.gradient[i] : capacity[i];
        if (i >= owned && !(std::isfinite(c) && c > 0.0)) {
            // A ghost at the rim of a process's halo misses neighbours: its own rows are not
            // used, and need only stay finite.
            effective_capacity[i] = capacity[i];
            continue;
        }
        if (!(std::isfinite(c) && c > 0.0)) {
            const int id = particle_ids.empty() ? i : particle_ids[i];
            throw Error("heat closure: effective heat capacity of particle " + std::to_string(id) + " is " +
                        std::to_string(c) + " (must be positive; c + dE/dT under the consistent closure)");
        }
        effective_capacity[i] = c;
    }
}

Model::Model(const System& system, const ModelOptions& options, const std::vector<TermFactory>& host_terms,
             std::vector<int> particle_ids)
    : impl_(std::make_unique<Impl>(system, options, host_terms, std::move(particle_ids))) {
    Vector y = initial_state();
    reset_flows(0.0, y.data());
}

Model::~Model() = default;

void Model::add_term(std::unique_ptr<Term> term) {
    impl_->add_term(std::move(term));
    Vector y = initial_state();
    reset_flows(0.0, y.data());
}

void Model::add_term(const TermFactory& factory) {
    std::unique_ptr<Term> term = impl_->build_term(factory);
    if (term) add_term(std::move(term));
}

Vector Model::initial_state() const {
    const Impl& m = *impl_;
    Vector y(m.layout.size());
    m.layout.positions(y.data()) = m.system.positions();
    m.layout.velocities(y.data()) = m.system.velocities();
    m.layout.temperatures(y.data()) = m.system.temperatures();
    // The prescribed values at t = 0, where a run starts.
    const std::vector<GroupCondition>& conditions = m.options.conditions;
    for (int i = 0; i < m.layout.particles; ++i) {
        for (int axis = 0; axis < m.layout.dim; ++axis) {
            const int holder = m.velocity_holder[std::size_t(i) * m.layout.dim + axis];
            if (holder >= 0) m.layout.velocities(y.data())(axis, i) = conditions[holder].velocity_at(0.0)[axis];
        }
        const int holder = m.temperature_holder[std::size_t(i)];
        if (holder >= 0) m.layout.temperatures(y.data())[i] = conditions[holder].temperature_at(0.0);
    }
    // Rigid members start as one body: at their mass-weighted mean velocity (momentum kept).
    m.rigid.equalize(m.system.masses(), m.layout.velocities(y.data()));
    return y;
}

const System& Model::system() const { return impl_->system; }
const ModelOptions& Model::options() const { return impl_->options; }
StateLayout Model::layout() const { return impl_->layout; }
std::int64_t Model::pattern_version() const { return impl_->neighbors.build_count(); }
std::int64_t Model::neighbor_rebuilds() const { return impl_->neighbors.build_count() - 1; }
std::int64_t Model::refused_states() const { return impl_->counters.skin_violations; }
std::int64_t Model::trial_rebuilds() const { return impl_->counters.trial_rebuilds; }
std::int64_t Model::model_evaluations() const { return impl_->counters.own_evaluations; }
const ModelCounters& Model::counters() const { return impl_->counters; }

bool Model::conservative_dynamics() const {
    // Only x' = v reads the velocities, and nothing heats: v' depends on x (and a constant T).
    return impl_->velocity_feeds_only_kinematics && !impl_->heat_in_part[index_of(RhsPart::Full)];
}

void Model::rhs(double t, const double* y, double* ydot, RhsPart part) {
    Impl& m = *impl_;
    ++m.counters.rhs_calls;
    m.evaluate(t, y, part, true);
    const StateLayout& L = m.layout;
    MatrixMap xdot = L.positions(ydot);
    MatrixMap vdot = L.velocities(ydot);
    VectorMap Tdot = L.temperatures(ydot);
    xdot = m.outputs.position_rate;
    const bool heat = m.heat_in_part[index_of(part)];
    const Vector& masses = m.system.masses();
    // Held rows follow the prescribed value's time derivative (x follows its integral). That
    // rate depends on t alone: it belongs to the explicit part (f_E + f_I = f).
    const bool prescribed_rates = part != RhsPart::Implicit;
    for (int i = 0; i < L.particles; ++i) {
        for (int axis = 0; axis < L.dim; ++axis) {
            if (!m.held_component(i, axis))
                vdot(axis, i) = m.outputs.force(axis, i) / masses[i];
            else
                vdot(axis, i) = prescribed_rates ? m.held_velocity_rate(i, axis, t) : 0.0;
        }
        if (!m.held_temperature(i))
            Tdot[i] = heat ? m.outputs.heat[i] / m.effective_capacity[i] : 0.0;
        else
            Tdot[i] = prescribed_rates ? m.held_temperature_rate(i, t) : 0.0;
    }
    // A rigid body's members share its acceleration: the sum of their forces (of this part) / M.
    m.rigid.set_member_rates(m.outputs.force, vdot);
    if (!Eigen::Map<const Eigen::VectorXd>(ydot, L.size()).allFinite()) {
        throw Error("model: the right-hand side is not finite at t = " + std::to_string(t));
    }
}

void Model::set_stop_flag(const std::atomic<bool>* flag) { impl_->stop_flag = flag; }

void Model::set_schedule_interval(double from, double to) {
    require(from <= to, "model: a schedule interval must not end before it starts");
    impl_->schedule_from = from;
    impl_->schedule_to = to;
    impl_->evaluated_part = -1;  // a rate at an end point may change
    impl_->last_full.valid = false;
}

void Model::Impl::throw_if_stop_requested() const {
    if (stop_flag != nullptr && stop_flag->load(std::memory_order_relaxed))
        throw StopRequested("model: evaluation abandoned on a stop request");
}

EnergyParts Model::energy_parts(const double* y, double t) { return impl_->energy_parts(t, y); }

EnergyParts Model::Impl::energy_parts(double t, const double* y) {
    FullEvaluationEnergy energy = last_full;
    if (!at_last_full_evaluation(t, y)) {
        if (at_accepted_step(t, y)) {
            energy = accepted;
        } else {
            evaluate(t, y, RhsPart::Full);
            energy = last_full;
        }
    }
    EnergyParts parts;
    const ConstMatrixMap v = layout.velocities(y);
    parts.kinetic = 0.5 * (v.leftCols(owned).colwise().squaredNorm().transpose().cwiseProduct(
                               system.masses().head(owned)))
                              .sum();
    parts.potential = energy.potential_energy;
    parts.thermal = capacity.head(owned).dot(layout.temperatures(y).head(owned));
    parts.dissipation_rate = energy.dissipation_rate;
    return parts;
}

double Model::energy(double t, const double* y) { return energy_parts(y, t).total(); }

Matrix Model::total_forces(const double* y, double t) {
    Impl& m = *impl_;
    m.evaluate(t, y, RhsPart::Full);
    return m.outputs.force;
}

ParticleFields Model::particle_fields(const double* y, double t) {
    Impl& m = *impl_;
    m.evaluate(t, y, RhsPart::Full);
    const int n = m.layout.particles;
    ParticleFields fields;
    for (const ParticleFieldInfo& info : particle_field_catalog()) fields.*info.member = Vector::Zero(n);
    const TermState state = m.state_at(t, y);
    for (const std::unique_ptr<Term>& term : m.terms) term->fill_fields(state, fields);
    fields.heating_power = m.outputs.heat;
    return fields;
}

void Model::Impl::remember_accepted_step(double t) {
    accepted = last_full;  // flow_rates() just evaluated the accepted state in full
    accepted_state = evaluated_state;
    accepted_time = t;
    accepted_build = evaluated_build;
}

FlowRates Model::Impl::flow_rates(double t, const double* y) {
    const std::int64_t before = counters.evaluations;
    evaluate(t, y, RhsPart::Full);
    counters.own_evaluations += counters.evaluations - before;
    const ConstMatrixMap v = layout.velocities(y);
    FlowRates rates;
    rates.dissipated = 2.0 * outputs.dissipation_rate;
    const TermState state = state_at(t, y);
    for (const std::unique_ptr<Term>& term : terms) rates.external += term->external_power(state);
    const bool paper = options.heat.closure == HeatClosure::Paper;
    // A holder supplies what keeps its rows on the prescribed values: (m a - F) . v on held
    // velocity components, (c + dE/dT) T' - P on held temperatures.
    const Vector& masses = system.masses();
    for (int i = 0; i < owned; ++i) {
        for (int axis = 0; axis < layout.dim; ++axis)
            if (held_component(i, axis))
                rates.prescribed += (masses[i] * held_velocity_rate(i, axis, t) - outputs.force(axis, i)) * v(axis, i);
        if (held_temperature(i))
            rates.reservoir += (capacity[i] + outputs.gradient[i]) * held_temperature_rate(i, t) - outputs.heat[i];
        else if (paper)
            rates.closure += outputs.gradient[i] * outputs.heat[i] / effective_capacity[i];
    }
    return rates;
}

void Model::Impl::update_neighbors_between_steps(const double* y) {
    // Rebuild now when the next step, moving as far as the last one did (twice, for margin),
    // could carry a particle past half the skin: its trial states then stay valid.
    const ConstMatrixMap x = layout.positions(y);
    const double moved = neighbors.max_displacement(system.box(), x);
    const double last_step = std::max(0.0, moved - displacement_at_last_step);
    if (moved + 2.0 * last_step > 0.5 * neighbors.skin()) {
        require(x.allFinite(), "model: a position is not finite");
        neighbors.build(system.box(), x);
        displacement_at_last_step = 0.0;
    } else {
        displacement_at_last_step = moved;
    }
}

void Model::step_accepted(double t, const double* y) {
    Impl& m = *impl_;
    m.update_neighbors_between_steps(y);
    const FlowRates now = m.flow_rates(t, y);
    m.remember_accepted_step(t);
    const double half_dt = 0.5 * (t - m.last_flow_time);
    m.flows.dissipated += half_dt * (now.dissipated + m.last_rates.dissipated);
    m.flows.reservoir_heat += half_dt * (now.reservoir + m.last_rates.reservoir);
    m.flows.prescribed_work += half_dt * (now.prescribed + m.last_rates.prescribed);
    m.flows.external_work += half_dt * (now.external + m.last_rates.external);
    m.flows.closure_defect += half_dt * (now.closure + m.last_rates.closure);
    m.last_rates = now;
    m.last_flow_time = t;
}

EnergyFlows Model::flows() const { return impl_->flows; }

const std::vector<int>& Model::particle_ids() const { return impl_->particle_ids; }

Vector Model::local_part(const double* whole) const { return Eigen::Map<const Vector>(whole, impl_->layout.size()); }

Vector Model::gather(const double* y) const { return Eigen::Map<const Vector>(y, impl_->layout.size()); }

void Model::set_owned_particles(int owned, std::vector<int> ids) {
    Impl& m = *impl_;
    require(owned >= 0 && owned <= m.layout.particles,
            fmt::format("Model::set_owned_particles: {} is not between 0 and the {} particles", owned,
                        m.layout.particles));
    require(ids.empty() || static_cast<int>(ids.size()) == m.layout.particles,
            "Model::set_owned_particles: one id per particle, or none");
    m.owned = owned;
    if (!ids.empty()) m.particle_ids = std::move(ids);
    // Cached scalars summed over the old set.
    m.evaluated_part = -1;
    m.last_full.valid = false;
    m.accepted.valid = false;
}

int Model::owned_particles() const { return impl_->owned; }

double Model::interaction_range() const { return impl_->range; }

double Model::neighbor_skin() const { return impl_->neighbors.skin(); }

void Model::restore_flows(const EnergyFlows& flows) { impl_->flows = flows; }

void Model::prepare_state(const double* y) {
    Impl& m = *impl_;
    const ConstMatrixMap x = m.layout.positions(y);
    require(x.allFinite(), "model: a position is not finite");
    m.neighbors.update(m.system.box(), x);
    m.displacement_at_last_step = m.neighbors.max_displacement(m.system.box(), x);
}

void Model::reset_flows(double t, const double* y) {
    Impl& m = *impl_;
    prepare_state(y);  // a (re)start may jump anywhere: the list must hold for y itself
    m.flows = EnergyFlows{};
    m.last_rates = m.flow_rates(t, y);
    m.last_flow_time = t;
}

}  // namespace mesotherm
