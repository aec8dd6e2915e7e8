#pragma once
// The conservative potential as a model term: forces (explicit) and dE/dT (read by the
// consistent closure, implicit). It keeps the per-particle energies the dissipation weights read.

#include "mesotherm/physics/conservative_potential.hpp"
#include "mesotherm/term.hpp"

namespace mesotherm {

class ConservativeTerm final : public Term {
public:
    ConservativeTerm(const PotentialParams& params, int dim);

    const char* name() const override { return "conservative"; }
    TermParts parts() const override;
    double range() const override { return potential_.cutoff(); }
    void evaluate(const TermState& state, TermOutputs& out) override;
    void add_jacobian(const TermState& state, JacobianSink& sink) override;
    void apply_jacobian(const TermState& state, const TermDirection& direction, TermOutputs& d) override;
    /// Phase (the pair weight alpha), per-particle potential energy and density.
    void fill_fields(const TermState& state, ParticleFields& fields) const override;

    const ConservativePotential& potential() const { return potential_; }
    /// Per-particle values of the last evaluation (energies e_i, densities, alpha, s).
    const ConservativeWorkspace& workspace() const { return work_; }

private:
    ConservativePotential potential_;
    ConservativeWorkspace work_;
    ConservativeJacobianWorkspace scratch_;
};

}  // namespace mesotherm
