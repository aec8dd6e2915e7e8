#pragma once
/// @file mixing.hpp
/// @brief Temperature dependence of the potential: the pair weight alpha(T) (beta = 1 - alpha).
///
/// Every mode is twice continuously differentiable in T, so dE/dT and its derivative stay
/// continuous for adaptive integrators (see docs/theory.md, Part I, "Mixing").

#include "mesotherm/physics/potential_params.hpp"

namespace mesotherm {

/// A function of temperature with its first and second derivative.
struct TemperatureFactor {
    double value = 0.0;   ///< f(T)
    double first = 0.0;   ///< df/dT
    double second = 0.0;  ///< d2f/dT2
};

/// Half-width, in units of Tc, over which linear mixing's corner at Tc is rounded (C2).
inline constexpr double kLinearCornerHalfWidth = 0.02;

/// The pair weight alpha(T) of @p params (eq. 11 corrected, or constant, or a smoothed step).
///
/// Constant: alpha. Linear: 1 - T/Tc, rounded C2 to 0 over |T - Tc| < 0.02 Tc, exactly 0
/// above; below T = 0 (only reached by trial steps) it continues linearly, so there is no kink.
/// FirstOrder: 1 - smootherstep over [Tm - width/2, Tm + width/2] (C2; width -> 0 is the jump).
TemperatureFactor pair_weight(const PotentialParams& params, double temperature);

/// The pair weight of particle @p particle: as above, with its own Tm and width when
/// params.particle_Tm is set (particles of several materials, first-order mixing).
TemperatureFactor pair_weight(const PotentialParams& params, double temperature, int particle);

/// The C2 ramp max(0, x) rounded over |x| < h: 0, 2h (t^3 - t^4/2) with t = (x + h)/(2h), x.
TemperatureFactor smooth_ramp(double x, double h);

/// The quintic smootherstep 6t^5 - 15t^4 + 10t^3 of t = (x - lo)/(hi - lo), clamped to [0, 1];
/// derivatives are with respect to x.
TemperatureFactor smootherstep(double x, double lo, double hi);

// Defined here so per-bond loops (the pair switch) inline it.
inline TemperatureFactor smootherstep(double x, double lo, double hi) {
    if (x <= lo) return {0.0, 0.0, 0.0};
    if (x >= hi) return {1.0, 0.0, 0.0};
    const double span = hi - lo;
    const double t = (x - lo) / span;
    const double t2 = t * t;
    return {t2 * t * (10.0 - 15.0 * t + 6.0 * t2), 30.0 * t2 * (1.0 - t) * (1.0 - t) / span,
            60.0 * t * (1.0 - t) * (1.0 - 2.0 * t) / (span * span)};
}

}  // namespace mesotherm
