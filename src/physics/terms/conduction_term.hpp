#pragma once
// Heat conduction between neighbours as a model term (heat, implicit).

#include "mesotherm/physics/heat_params.hpp"
#include "mesotherm/term.hpp"

namespace mesotherm {

class ConductionTerm final : public Term {
public:
    ConductionTerm(const HeatParams& params, double r0);

    const char* name() const override { return "conduction"; }
    TermParts parts() const override;
    double range() const override { return params_.radius * r0_; }
    void evaluate(const TermState& state, TermOutputs& out) override;
    void add_jacobian(const TermState& state, JacobianSink& sink) override;
    void apply_jacobian(const TermState& state, const TermDirection& direction, TermOutputs& d) override;

private:
    HeatParams params_;
    double r0_;
};

}  // namespace mesotherm
