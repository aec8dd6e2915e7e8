#pragma once
// External forces on groups (the [[group]] force of a case) as a model term (explicit).

#include "mesotherm/term.hpp"

namespace mesotherm {

class LoadTerm final : public Term {
public:
    /// @p forces is D x N (zero rows for held-velocity particles).
    explicit LoadTerm(Matrix forces) : forces_(std::move(forces)) {}

    const char* name() const override { return "loads"; }
    TermParts parts() const override {
        TermParts p;
        p.force = SplitPart::Explicit;
        return p;
    }
    void evaluate(const TermState&, TermOutputs& out) override { out.force += forces_; }
    void add_jacobian(const TermState&, JacobianSink&) override {}
    void apply_jacobian(const TermState&, const TermDirection&, TermOutputs&) override {}

    /// sum over the owned particles of F_i . v_i (held-velocity particles carry no load).
    double external_power(const TermState& state) const override {
        double power = 0.0;
        for (int i = 0; i < state.owned; ++i) power += forces_.col(i).dot(state.v.col(i));
        return power;
    }

private:
    Matrix forces_;
};

}  // namespace mesotherm
