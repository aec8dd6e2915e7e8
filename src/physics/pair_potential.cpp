#include "mesotherm/physics/pair_potential.hpp"

#include <algorithm>
#include <cmath>

#include "mesotherm/error.hpp"

namespace mesotherm {

PairPotential::PairPotential(const PotentialParams& params)
    : V0_(params.V0), r0_(params.r0), cutoff_(params.pair_cutoff * params.r0),
      switch_start_(0.8 * params.pair_cutoff * params.r0) {}

namespace {

/// s as a function of v = 1 - T/Tc near Tc: s = sqrt(2v - v^2) for v >= delta, and below it
/// the quintic v^3 (k0 + k1 t + k2 t^2) (t = v / delta) matching s, s', s'' at v = delta.
TemperatureFactor regularised_scale(double v) {
    const double delta = kAttractionScaleBlend;
    if (v >= delta) {
        const double s = std::sqrt(v * (2.0 - v));
        return {s, (1.0 - v) / s, -1.0 / (s * s * s)};
    }
    if (v <= 0.0) return {0.0, 0.0, 0.0};
    const double sd = std::sqrt(delta * (2.0 - delta));
    const double y0 = sd, y1 = delta * (1.0 - delta) / sd, y2 = -delta * delta / (sd * sd * sd);
    const double k2 = 0.5 * (y2 + 12.0 * y0 - 6.0 * y1);
    const double k1 = y1 - 3.0 * y0 - 2.0 * k2;
    const double k0 = y0 - k1 - k2;
    const double t = v / delta;
    const double t2 = t * t;
    return {t2 * t * (k0 + k1 * t + k2 * t2), t2 * (3.0 * k0 + 4.0 * k1 * t + 5.0 * k2 * t2) / delta,
            t * (6.0 * k0 + 12.0 * k1 * t + 20.0 * k2 * t2) / (delta * delta)};
}

}  // namespace

TemperatureFactor attraction_scale(const PotentialParams& params, double temperature) {
    if (params.pair == PairForm::LennardJones) return {1.0, 0.0, 0.0};
    const double u = temperature / params.Tc;
    if (u <= 0.0) {
        // Below T = 0 (trial steps only): the even continuation sqrt(1 - u^2) stays smooth.
        const double s = std::sqrt(1.0 - std::min(u * u, 1.0));
        if (s <= 0.0) return {0.0, 0.0, 0.0};
        return {s, -u / (s * params.Tc), -1.0 / (s * s * s * params.Tc * params.Tc)};
    }
    // In terms of v = 1 - u: d/dT = -(1/Tc) d/dv, d2/dT2 = (1/Tc^2) d2/dv2.
    const TemperatureFactor f = regularised_scale(1.0 - u);
    return {f.value, -f.first / params.Tc, f.second / (params.Tc * params.Tc)};
}

}  // namespace mesotherm
