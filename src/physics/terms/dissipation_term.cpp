#include "physics/terms/dissipation_term.hpp"

#include <cmath>


namespace mesotherm {

DissipationTerm::DissipationTerm(const DissipationParams& params, HeatingMode heating, double r0, double V0,
                                 const ConservativeTerm& weights_from)
    : params_(params), heating_(heating), r0_(r0), V0_(V0), conservative_(weights_from) {
    params_.validate();
}

TermParts DissipationTerm::parts() const {
    TermParts p;
    p.force = SplitPart::Implicit;
    p.heat = SplitPart::Implicit;
    return p;
}

bool DissipationTerm::reads(const Term& other) const {
    return params_.weight == DissipationWeight::PotentialShare && &other == &conservative_;
}

void DissipationTerm::evaluate(const TermState& state, TermOutputs& out) {
    const int n = static_cast<int>(state.x.cols());
    if (weights_.size() != n) weights_.resize(n);
    if (params_.weight == DissipationWeight::Unit) {
        weights_.setConstant(V0_);
    } else {
        const std::vector<double>& e = conservative_.workspace().particle_energy;
        for (int i = 0; i < n; ++i) weights_[i] = std::abs(e[i]);
    }
    fill_gradient_stencil(state.pairs, params_, r0_, stencil_);
    evaluate_dissipation(params_, heating_, stencil_, state.v, weights_, evaluation_);
    energy_jacobian_current_ = false;
    out.force += evaluation_.forces;
    out.heat += evaluation_.heating;
    out.dissipation_rate += state.owned == n ? evaluation_.total : evaluation_.per_particle.head(state.owned).sum();
}

void DissipationTerm::fill_fields(const TermState& state, ParticleFields& fields) const {
    const Matrix S = strain_rates(velocity_gradients(stencil_, state.v), static_cast<int>(state.x.rows()));
    fields.strain_rate = S.colwise().norm().transpose();
}

void DissipationTerm::add_jacobian(const TermState& state, JacobianSink& sink) {
    const bool only_friction = !sink.wants(Output::Force, Block::Position) && !sink.wants(Output::Heat, Block::Velocity) &&
                               !sink.wants(Output::Heat, Block::Position);
    if (only_friction) {
        if (sink.wants(Output::Force, Block::Velocity)) add_friction(state, sink);
    } else {
        add_dissipation_jacobian(params_, heating_, stencil_, state.v, weights_, scratch_, sink);
    }
    // The weights |e_i| depend on x and T only.
    const bool weight_blocks_wanted = sink.wants(Output::Force, Block::Position) ||
                                      sink.wants(Output::Force, Block::Temperature) ||
                                      sink.wants(Output::Heat, Block::Position) ||
                                      sink.wants(Output::Heat, Block::Temperature);
    if (params_.weight == DissipationWeight::PotentialShare && weight_blocks_wanted) add_weight_dependence(state, sink);
}

void DissipationTerm::add_friction(const TermState& state, JacobianSink& sink) {
    const std::vector<char>* members = sink.compact_members();
    if (members == nullptr) {
        add_friction_rows(params_, stencil_, weights_, sink);
        return;
    }
    // The compact fit of each particle carries its full fit's confidence beside its own.
    const int n = static_cast<int>(state.x.cols());
    if (compact_weights_.size() != n) compact_weights_.resize(n);
    for (int i = 0; i < n; ++i) compact_weights_[i] = weights_[i] * stencil_.confidence[i];
    fill_gradient_stencil(state.pairs, params_, r0_, *members, compact_stencil_);
    add_friction_rows(params_, compact_stencil_, compact_weights_, sink);
    // Needed again only at the next set-up: give its memory back before the factorisation's peak.
    compact_stencil_ = GradientStencil{};
}

void DissipationTerm::add_weight_dependence(const TermState& state, JacobianSink& sink) {
    // w_i = |e_i|: d(F, q)/d var_m += d(F, q)/dw_i * sign(e_i) de_i/d var_m.
    const ConservativeWorkspace& work = conservative_.workspace();
    const int n = static_cast<int>(state.x.cols());
    const int dim = static_cast<int>(state.x.rows());
    const ParticleEnergyJacobian& de = energy_jacobian(state);
    for (int i = 0; i < n; ++i) {
        const double e = work.particle_energy[i];
        const double sign = e > 0.0 ? 1.0 : (e < 0.0 ? -1.0 : 0.0);
        if (sign == 0.0) continue;
        for (std::int64_t k = de.offsets[i]; k < de.offsets[i + 1]; ++k) {
            const int m = de.particle[k];
            double dwx[3] = {0.0, 0.0, 0.0};
            for (int a = 0; a < dim; ++a) dwx[a] = sign * de.d_position(a, k);
            const double dwT = sign * de.d_temperature[k];
            add_weight_chain_rule(heating_, stencil_, evaluation_, state.v, i, Block::Position, m, dwx, sink);
            add_weight_chain_rule(heating_, stencil_, evaluation_, state.v, i, Block::Temperature, m, &dwT, sink);
        }
    }
}

const ParticleEnergyJacobian& DissipationTerm::energy_jacobian(const TermState& state) {
    if (!energy_jacobian_current_) {
        particle_energy_jacobian(conservative_.potential(), state.pairs, conservative_.workspace(), energy_jacobian_);
        energy_jacobian_current_ = true;
    }
    return energy_jacobian_;
}

void DissipationTerm::apply_jacobian(const TermState& state, const TermDirection& direction, TermOutputs& d) {
    const int n = static_cast<int>(state.x.cols());
    if (weight_change_.size() != n) weight_change_.resize(n);
    weight_change_.setZero();
    if (params_.weight == DissipationWeight::PotentialShare) weigh_direction(state, direction);
    add_dissipation_product(params_, heating_, stencil_, state.v, weights_, evaluation_, direction.dx, direction.dv,
                            weight_change_, product_work_, d.force, d.heat);
}

void DissipationTerm::weigh_direction(const TermState& state, const TermDirection& direction) {
    // w_i = |e_i|: dw_i = sign(e_i) (de_i/dx . dx + de_i/dT dT) over the particles e_i depends on.
    const ConservativeWorkspace& work = conservative_.workspace();
    const ParticleEnergyJacobian& de = energy_jacobian(state);
    const int n = static_cast<int>(state.x.cols());
    for (int i = 0; i < n; ++i) {
        const double e = work.particle_energy[i];
        const double sign = e > 0.0 ? 1.0 : (e < 0.0 ? -1.0 : 0.0);
        if (sign == 0.0) continue;
        double change = 0.0;
        for (std::int64_t k = de.offsets[i]; k < de.offsets[i + 1]; ++k) {
            const int m = de.particle[k];
            change += de.d_position.col(k).dot(direction.dx.col(m)) + de.d_temperature[k] * direction.dT[m];
        }
        weight_change_[i] = sign * change;
    }
}

}  // namespace mesotherm
