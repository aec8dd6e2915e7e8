#pragma once
// External forces as a model term (explicit): the [[group]] forces of a case, constant or
// following a schedule in t, and the body force m_i g. They act on free velocity components
// only (a held component's load is taken up by its holder) and depend on no state variable,
// so their Jacobian is zero.

#include <utility>
#include <vector>

#include "mesotherm/term.hpp"
#include "mesotherm/time_function.hpp"

namespace mesotherm {

class LoadTerm final : public Term {
public:
    /// A group force that follows a schedule: per-particle force @p force(t) on @p particles.
    struct ScheduledLoad {
        VectorTimeFunction force;
        std::vector<int> particles;
    };

    /// @p constant_forces is D x N (zero on held components); @p free is D x N, 1 on the free
    /// components the scheduled loads act on and 0 on held ones.
    LoadTerm(Matrix constant_forces, Matrix free, std::vector<ScheduledLoad> scheduled)
        : constant_(std::move(constant_forces)), free_(std::move(free)), scheduled_(std::move(scheduled)) {}

    const char* name() const override { return "loads"; }
    TermParts parts() const override {
        TermParts p;
        p.force = SplitPart::Explicit;
        return p;
    }
    void evaluate(const TermState& state, TermOutputs& out) override {
        out.force += constant_;
        for (const ScheduledLoad& load : scheduled_) {
            const Vec3 f = load.force.value(state.t);
            for (int i : load.particles)
                for (int axis = 0; axis < constant_.rows(); ++axis) out.force(axis, i) += free_(axis, i) * f[axis];
        }
    }
    void add_jacobian(const TermState&, JacobianSink&) override {}
    void apply_jacobian(const TermState&, const TermDirection&, TermOutputs&) override {}

    /// sum over the owned particles of F_i(t) . v_i (held components carry no load).
    double external_power(const TermState& state) const override {
        double power = 0.0;
        for (int i = 0; i < state.owned; ++i) power += constant_.col(i).dot(state.v.col(i));
        for (const ScheduledLoad& load : scheduled_) {
            const Vec3 f = load.force.value(state.t);
            for (int i : load.particles) {
                if (i >= state.owned) continue;
                for (int axis = 0; axis < constant_.rows(); ++axis) power += free_(axis, i) * f[axis] * state.v(axis, i);
            }
        }
        return power;
    }

private:
    Matrix constant_;
    Matrix free_;
    std::vector<ScheduledLoad> scheduled_;
};

}  // namespace mesotherm
