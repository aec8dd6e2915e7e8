#include "mesotherm/physics/pair_potential.hpp"

#include <algorithm>
#include <cmath>

#include "mesotherm/error.hpp"

namespace mesotherm {

TemperatureFactor switching_function(double r, double r_on, double r_c) {
    if (r <= r_on) return {1.0, 0.0, 0.0};
    if (r >= r_c) return {0.0, 0.0, 0.0};
    // The step in x = -r from -r_c to -r_on: evaluated directly (not 1 - step) so S >= 0 to
    // the last bit near r_c; d/dr = -d/dx.
    const TemperatureFactor down = smootherstep(-r, -r_c, -r_on);
    return {down.value, -down.first, down.second};
}

PairPotential::PairPotential(const PotentialParams& params)
    : V0_(params.V0), r0_(params.r0), cutoff_(params.pair_cutoff * params.r0),
      switch_start_(0.8 * params.pair_cutoff * params.r0) {}

PairTerms PairPotential::terms(double r) const {
    PairTerms t;
    if (r >= cutoff_) return t;
    require(r > 0.0, "pair potential evaluated at zero distance (two particles coincide)");
    const double inv = r0_ / r;
    const double inv6 = std::pow(inv, 6);
    const double inv12 = inv6 * inv6;
    // Unswitched parts u = V0 (r0/r)^12 and w = 2 V0 (r0/r)^6 with their r-derivatives.
    const double u = V0_ * inv12, du = -12.0 * u / r, ddu = 156.0 * u / (r * r);
    const double w = 2.0 * V0_ * inv6, dw = -6.0 * w / r, ddw = 42.0 * w / (r * r);
    const TemperatureFactor S = switching_function(r, switch_start_, cutoff_);
    t.repulsion = u * S.value;
    t.d_repulsion = du * S.value + u * S.first;
    t.dd_repulsion = ddu * S.value + 2.0 * du * S.first + u * S.second;
    t.attraction = w * S.value;
    t.d_attraction = dw * S.value + w * S.first;
    t.dd_attraction = ddw * S.value + 2.0 * dw * S.first + w * S.second;
    return t;
}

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
