#pragma once
// Smooth walls ([[wall]] of a case) as a model term: a conservative force -U'(h) n on every
// particle within a wall's cutoff, its energy in the potential energy (explicit, like the
// conservative forces). A moving wall does work on the particles: its external power.

#include <vector>

#include "mesotherm/physics/wall_params.hpp"
#include "mesotherm/term.hpp"

namespace mesotherm {

class WallTerm final : public Term {
public:
    /// @p walls are validated; their normals are normalised here. @p ids name particles in errors.
    WallTerm(std::vector<WallParams> walls, std::vector<int> ids);

    const char* name() const override { return "walls"; }
    TermParts parts() const override {
        TermParts p;
        p.force = SplitPart::Explicit;
        return p;
    }
    void evaluate(const TermState& state, TermOutputs& out) override;
    /// d F_i / d x_i = -U''(h) n n^T for each wall within reach.
    void add_jacobian(const TermState& state, JacobianSink& sink) override;
    void apply_jacobian(const TermState& state, const TermDirection& direction, TermOutputs& d) override;
    /// sum over the owned particles and walls of F_i . w (a resting wall does no work).
    double external_power(const TermState& state) const override;

private:
    /// The distance of particle @p i from wall @p wall at @p state (throws for lj93 at h <= 0).
    double distance(const TermState& state, const WallParams& wall, int i) const;

    std::vector<WallParams> walls_;
    std::vector<int> ids_;
};

}  // namespace mesotherm
