#include "physics/terms/conservative_term.hpp"

namespace mesotherm {

ConservativeTerm::ConservativeTerm(const PotentialParams& params, int dim) : potential_(params, dim) {}

TermParts ConservativeTerm::parts() const {
    TermParts p;
    p.force = SplitPart::Explicit;
    p.temperature_gradient = true;
    return p;
}

void ConservativeTerm::evaluate(const TermState& state, TermOutputs& out) {
    potential_.evaluate(state.pairs, state.T.data(), work_, out.force.data(), out.temperature_gradient.data());
    out.potential_energy += work_.energy(state.owned);
}

void ConservativeTerm::fill_fields(const TermState& state, ParticleFields& fields) const {
    const int n = static_cast<int>(state.x.cols());
    fields.pair_weight.resize(n);
    for (int i = 0; i < n; ++i) fields.pair_weight[i] = work_.alpha[i].value;
    fields.potential_energy = Eigen::Map<const Vector>(work_.particle_energy.data(), n);
    fields.density = Eigen::Map<const Vector>(work_.density.data(), n);
}

void ConservativeTerm::add_jacobian(const TermState& state, JacobianSink& sink) {
    // Conservative forces and dE/dT depend on x and T only: nothing for a velocity-only sink.
    const bool wanted = sink.wants(Output::Force, Block::Position) || sink.wants(Output::Force, Block::Temperature) ||
                        sink.wants(Output::TemperatureGradient, Block::Position) ||
                        sink.wants(Output::TemperatureGradient, Block::Temperature);
    if (wanted) potential_.add_jacobian(state.pairs, work_, scratch_, sink);
}

void ConservativeTerm::apply_jacobian(const TermState& state, const TermDirection& direction, TermOutputs& d) {
    potential_.apply_jacobian(state.pairs, work_, scratch_, direction.dx.data(), direction.dT.data(), d.force.data(),
                              d.temperature_gradient.data());
}

}  // namespace mesotherm
