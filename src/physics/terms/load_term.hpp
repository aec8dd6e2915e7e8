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

    /// The external force on every particle, D x N.
    const Matrix& forces() const { return forces_; }

private:
    Matrix forces_;
};

}  // namespace mesotherm
