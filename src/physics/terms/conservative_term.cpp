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
    out.potential_energy += work_.energy();
}

void ConservativeTerm::add_jacobian(const TermState& state, JacobianSink& sink) {
    potential_.add_jacobian(state.pairs, work_, scratch_, sink);
}

void ConservativeTerm::apply_jacobian(const TermState& state, const TermDirection& direction, TermOutputs& d) {
    potential_.apply_jacobian(state.pairs, work_, scratch_, direction.dx.data(), direction.dT.data(), d.force.data(),
                              d.temperature_gradient.data());
}

}  // namespace mesotherm
