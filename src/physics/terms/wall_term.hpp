#pragma once
// Smooth walls ([[wall]] of a case) as a model term: a conservative force -U'(h) grad h on every
// particle within a wall's cutoff, h its distance from the plane or the shape's surface, its
// energy in the potential energy (explicit, like the conservative forces). A moving wall does
// work on the particles: its external power.

#include <vector>

#include "mesotherm/physics/wall_params.hpp"
#include "mesotherm/term.hpp"

namespace mesotherm {

class WallTerm final : public Term {
public:
    /// @p walls are validated; their normals are normalised here. @p ids name particles in errors.
    /// A shape wall sees positions folded into @p box along its periodic axes (positions are
    /// stored unwrapped; check_wall_fits keeps the shape and its reach inside the box there).
    WallTerm(std::vector<WallParams> walls, std::vector<int> ids, const Box& box);

    const char* name() const override { return "walls"; }
    TermParts parts() const override {
        TermParts p;
        p.force = SplitPart::Explicit;
        return p;
    }
    void evaluate(const TermState& state, TermOutputs& out) override;
    /// d F_i / d x_i = -U''(h) grad h grad h^T - U'(h) Hess h for each wall within reach (a
    /// plane: Hess h = 0).
    void add_jacobian(const TermState& state, JacobianSink& sink) override;
    void apply_jacobian(const TermState& state, const TermDirection& direction, TermOutputs& d) override;
    /// sum over the owned particles and walls of F_i . w (a resting wall does no work).
    double external_power(const TermState& state) const override;

private:
    /// The distance h of particle @p i from @p wall at @p state with dh/dx_i and d2h/dx_i^2
    /// (throws for lj93 at h <= 0).
    SurfaceDistance distance(const TermState& state, const WallParams& wall, int i) const;

    std::vector<WallParams> walls_;
    std::vector<int> ids_;
    Box box_;
};

}  // namespace mesotherm
