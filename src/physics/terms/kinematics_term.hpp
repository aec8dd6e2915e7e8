#pragma once
// x' = v as a model term: implicit by default (options.implicit_kinematics), explicit otherwise.

#include "mesotherm/term.hpp"

namespace mesotherm {

class KinematicsTerm final : public Term {
public:
    explicit KinematicsTerm(SplitPart part) : part_(part) {}

    const char* name() const override { return "kinematics"; }
    TermParts parts() const override;
    bool depends_on_velocity() const override { return true; }
    void evaluate(const TermState& state, TermOutputs& out) override { out.position_rate += state.v; }
    void add_jacobian(const TermState& state, JacobianSink& sink) override;
    void apply_jacobian(const TermState&, const TermDirection& direction, TermOutputs& d) override {
        d.position_rate += direction.dv;
    }

private:
    SplitPart part_;
};

}  // namespace mesotherm
