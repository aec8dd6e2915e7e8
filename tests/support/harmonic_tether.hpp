#pragma once
// A toy physics term written outside the library, as a host would: every particle is tied to an
// anchor by a spring, F_i = -k (x_i - a_i), energy k/2 |x_i - a_i|^2. It shows that a new term is
// one file plus one registration line (Model::add_term), with no change to model code.

#include "mesotherm/term.hpp"

namespace mesotherm::testing {

class HarmonicTether final : public Term {
public:
    HarmonicTether(Matrix anchors, double stiffness, SplitPart part)
        : anchors_(std::move(anchors)), stiffness_(stiffness), part_(part) {}

    const char* name() const override { return "harmonic tether"; }
    TermParts parts() const override {
        TermParts p;
        p.force = part_;
        return p;
    }
    void evaluate(const TermState& state, TermOutputs& out) override {
        out.force.noalias() -= stiffness_ * (state.x - anchors_);
        out.potential_energy += 0.5 * stiffness_ * (state.x - anchors_).squaredNorm();
    }
    void add_jacobian(const TermState& state, JacobianSink& sink) override {
        const double block[9] = {-stiffness_, 0, 0, 0, -stiffness_, 0, 0, 0, -stiffness_};
        const double block2[4] = {-stiffness_, 0, 0, -stiffness_};
        for (int i = 0; i < state.x.cols(); ++i)
            sink.add(Output::Force, Block::Position, i, i, state.x.rows() == 2 ? block2 : block);
    }
    void apply_jacobian(const TermState&, const TermDirection& direction, TermOutputs& d) override {
        d.force.noalias() -= stiffness_ * direction.dx;
    }

private:
    Matrix anchors_;
    double stiffness_;
    SplitPart part_;
};

}  // namespace mesotherm::testing
