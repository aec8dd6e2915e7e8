#pragma once
/// @file pair_potential.hpp
/// @brief Pair potentials of docs/theory.md, Part I section 1 (equation numbers are the paper's): Lennard-Jones (eq. 2) and Ostermeyer (eq. 1).
///
/// Both are written phi(r) = R(r) - s A(r), with repulsion R = V0 (r0/r)^12 S(r) and
/// attraction A = 2 V0 (r0/r)^6 S(r), S the C2 switching polynomial over the last 20% of the
/// cutoff. Lennard-Jones has s = 1; Ostermeyer's bond (i, j) has s = (s(T_i) + s(T_j)) / 2.

#include <cmath>

#include "mesotherm/error.hpp"
#include "mesotherm/physics/mixing.hpp"
#include "mesotherm/physics/potential_params.hpp"

namespace mesotherm {

/// Repulsive and attractive parts of a pair at one distance, with first and second r-derivatives.
struct PairTerms {
    double repulsion = 0.0, d_repulsion = 0.0, dd_repulsion = 0.0;  ///< R, R', R''
    double attraction = 0.0, d_attraction = 0.0, dd_attraction = 0.0;  ///< A, A', A''

    /// phi = R - s A.
    double energy(double s) const { return repulsion - s * attraction; }
    /// dphi/dr.
    double first(double s) const { return d_repulsion - s * d_attraction; }
    /// d2phi/dr2.
    double second(double s) const { return dd_repulsion - s * dd_attraction; }
};

/// @var mesotherm::PairTerms::repulsion
/// R(r), the switched repulsion (energy).
/// @var mesotherm::PairTerms::d_repulsion
/// R'(r) = dR/dr.
/// @var mesotherm::PairTerms::attraction
/// A(r), the switched attraction before the scale s (energy).
/// @var mesotherm::PairTerms::d_attraction
/// A'(r) = dA/dr.

/// Fraction of the Ostermeyer attraction scale s(T) near Tc that is regularised: s is exact
/// for T <= (1 - 0.1) Tc, a quintic reaching 0 with zero slope and curvature at Tc above.
inline constexpr double kAttractionScaleBlend = 0.1;

/// The switched radial pair potential of a PotentialParams.
class PairPotential {
public:
    /// Reads V0, r0 and pair_cutoff from @p params (validated).
    explicit PairPotential(const PotentialParams& params);

    /// R, A and their derivatives at distance @p r (> 0); all zero at r >= cutoff().
    PairTerms terms(double r) const;
    /// Outer cutoff rc = pair_cutoff * r0.
    double cutoff() const { return cutoff_; }
    /// Where the switching starts: 0.8 rc.
    double switch_start() const { return switch_start_; }

private:
    double V0_;
    double r0_;
    double cutoff_;
    double switch_start_;
};

/// The C2 switching function S(r): 1 below @p r_on, 0 above @p r_c, the quintic
/// 1 - 10t^3 + 15t^4 - 6t^5 of t = (r - r_on)/(r_c - r_on) between.
TemperatureFactor switching_function(double r, double r_on, double r_c);

/// Ostermeyer's attraction scale s(T) = sqrt(1 - (T/Tc)^2) (regularised near Tc, 0 above);
/// 1 for the Lennard-Jones form.
TemperatureFactor attraction_scale(const PotentialParams& params, double temperature);

// Defined here so per-bond loops inline them.

inline TemperatureFactor switching_function(double r, double r_on, double r_c) {
    if (r <= r_on) return {1.0, 0.0, 0.0};
    if (r >= r_c) return {0.0, 0.0, 0.0};
    // The step in x = -r from -r_c to -r_on: evaluated directly (not 1 - step) so S >= 0 to
    // the last bit near r_c; d/dr = -d/dx.
    const TemperatureFactor down = smootherstep(-r, -r_c, -r_on);
    return {down.value, -down.first, down.second};
}

inline PairTerms PairPotential::terms(double r) const {
    PairTerms t;
    if (r >= cutoff_) return t;
    require(r > 0.0, "pair potential evaluated at zero distance (two particles coincide)");
    // One division per bond: everything else multiplies by 1/r.
    const double inv_r = 1.0 / r;
    const double inv = r0_ * inv_r;
    const double inv2 = inv * inv;
    const double inv6 = inv2 * inv2 * inv2;
    const double inv12 = inv6 * inv6;
    const double inv_r2 = inv_r * inv_r;
    // Unswitched parts u = V0 (r0/r)^12 and w = 2 V0 (r0/r)^6 with their r-derivatives.
    const double u = V0_ * inv12, du = -12.0 * u * inv_r, ddu = 156.0 * u * inv_r2;
    const double w = 2.0 * V0_ * inv6, dw = -6.0 * w * inv_r, ddw = 42.0 * w * inv_r2;
    if (r <= switch_start_) {
        t.repulsion = u;
        t.d_repulsion = du;
        t.dd_repulsion = ddu;
        t.attraction = w;
        t.d_attraction = dw;
        t.dd_attraction = ddw;
        return t;
    }
    const TemperatureFactor S = switching_function(r, switch_start_, cutoff_);
    t.repulsion = u * S.value;
    t.d_repulsion = du * S.value + u * S.first;
    t.dd_repulsion = ddu * S.value + 2.0 * du * S.first + u * S.second;
    t.attraction = w * S.value;
    t.d_attraction = dw * S.value + w * S.first;
    t.dd_attraction = ddw * S.value + 2.0 * dw * S.first + w * S.second;
    return t;
}

}  // namespace mesotherm
