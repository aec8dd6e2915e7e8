#include "mesotherm/physics/mixing.hpp"

namespace mesotherm {

TemperatureFactor smooth_ramp(double x, double h) {
    if (x <= -h) return {0.0, 0.0, 0.0};
    if (x >= h) return {x, 1.0, 0.0};
    // Integral of the cubic smoothstep: slope rises 0 -> 1 with zero curvature at both ends.
    const double t = (x + h) / (2.0 * h);
    return {2.0 * h * (t * t * t - 0.5 * t * t * t * t), 3.0 * t * t - 2.0 * t * t * t,
            6.0 * t * (1.0 - t) / (2.0 * h)};
}

TemperatureFactor pair_weight(const PotentialParams& params, double temperature) {
    switch (params.mixing) {
    case MixingMode::Constant:
        return {params.alpha, 0.0, 0.0};
    case MixingMode::Linear: {
        // alpha = ramp(1 - T/Tc): chain rule gives d/dT = -(1/Tc) d/dx, d2/dT2 = (1/Tc^2) d2/dx2.
        const TemperatureFactor r = smooth_ramp(1.0 - temperature / params.Tc, kLinearCornerHalfWidth);
        return {r.value, -r.first / params.Tc, r.second / (params.Tc * params.Tc)};
    }
    case MixingMode::FirstOrder: {
        const TemperatureFactor step =
            smootherstep(temperature, params.Tm - 0.5 * params.width, params.Tm + 0.5 * params.width);
        return {1.0 - step.value, -step.first, -step.second};
    }
    }
    return {1.0, 0.0, 0.0};
}

TemperatureFactor pair_weight(const PotentialParams& params, double temperature, int particle) {
    if (params.particle_Tm.empty() || params.mixing != MixingMode::FirstOrder) return pair_weight(params, temperature);
    const double Tm = params.particle_Tm[std::size_t(particle)];
    const double half = 0.5 * params.particle_width[std::size_t(particle)];
    const TemperatureFactor step = smootherstep(temperature, Tm - half, Tm + half);
    return {1.0 - step.value, -step.first, -step.second};
}

}  // namespace mesotherm
