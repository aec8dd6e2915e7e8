#pragma once
// Dissipation (forces and heating, implicit) as a model term. With potential-share weights it
// reads the conservative term's per-particle energies at the same state.

#include "mesotherm/physics/dissipation.hpp"
#include "mesotherm/physics/particle_energy_jacobian.hpp"
#include "physics/terms/conservative_term.hpp"

namespace mesotherm {

class DissipationTerm final : public Term {
public:
    /// @p weights_from must outlive the term; it is read when params.weight is PotentialShare.
    DissipationTerm(const DissipationParams& params, HeatingMode heating, double r0, double V0,
                    const ConservativeTerm& weights_from);

    const char* name() const override { return "dissipation"; }
    TermParts parts() const override;
    double range() const override { return params_.radius * r0_; }
    bool reads(const Term& other) const override;
    bool depends_on_velocity() const override { return true; }
    void evaluate(const TermState& state, TermOutputs& out) override;
    void add_jacobian(const TermState& state, JacobianSink& sink) override;
    void apply_jacobian(const TermState& state, const TermDirection& direction, TermOutputs& d) override;
    /// The strain-rate magnitude |S_i| at the state of the last evaluate().
    void fill_fields(const TermState& state, ParticleFields& fields) const override;

    /// The stencil and the evaluation of the last evaluate().
    const GradientStencil& stencil() const { return stencil_; }
    const DissipationEvaluation& evaluation() const { return evaluation_; }

private:
    void add_weight_dependence(const TermState& state, JacobianSink& sink);
    /// The Force-Velocity blocks alone (a preconditioner): exact, or compact when the sink asks.
    void add_friction(const TermState& state, JacobianSink& sink);
    /// de_i/d(x, T) at the state of the last evaluate(), computed once for all the products
    /// and Jacobians taken there (GMRES asks for many products at one state).
    const ParticleEnergyJacobian& energy_jacobian(const TermState& state);
    /// weight_change_ = the change of the potential-share weights along @p direction.
    void weigh_direction(const TermState& state, const TermDirection& direction);

    DissipationParams params_;
    HeatingMode heating_;
    double r0_;
    double V0_;
    const ConservativeTerm& conservative_;
    GradientStencil stencil_;
    DissipationEvaluation evaluation_;
    Vector weights_;
    ParticleEnergyJacobian energy_jacobian_;
    bool energy_jacobian_current_ = false;  // energy_jacobian_ belongs to the last evaluate()
    DissipationJacobianWorkspace scratch_;
    GradientStencil compact_stencil_;   // the preconditioner's compact stencil (JacobianSink::compact_members)
    Vector compact_weights_;            // w_i chi_i of the full stencil, for the compact one
    DissipationProductWorkspace product_work_;
    Vector weight_change_;
};

}  // namespace mesotherm
