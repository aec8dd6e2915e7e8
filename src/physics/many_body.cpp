#include "mesotherm/physics/many_body.hpp"

#include <cmath>

#include "mesotherm/error.hpp"
#include "mesotherm/lattice.hpp"

namespace mesotherm {
namespace {

/// x^e with its x-derivatives; below kPowerGuard the cubic c1 x + c2 x^2 + c3 x^3 that
/// matches value, slope and curvature at the guard (finite at x = 0 for any e > 0).
struct Power {
    double value, first, second;
};

Power guarded_power(double x, double e) {
    const double g = kPowerGuard;
    if (x >= g) {
        const double v = std::pow(x, e);
        return {v, e * v / x, e * (e - 1.0) * v / (x * x)};
    }
    // In t = x / g: y0, y1, y2 are the value and scaled derivatives of x^e at x = g.
    const double y0 = std::pow(g, e), y1 = e * y0, y2 = e * (e - 1.0) * y0;
    const double k3 = 0.5 * y2 - y1 + y0;
    const double k2 = y1 - y0 - 2.0 * k3;
    const double k1 = y0 - k2 - k3;
    const double t = x / g;
    return {t * (k1 + t * (k2 + t * k3)), (k1 + t * (2.0 * k2 + 3.0 * k3 * t)) / g,
            (2.0 * k2 + 6.0 * k3 * t) / (g * g)};
}

}  // namespace

ManyBodyEnergy::ManyBodyEnergy(const PotentialParams& params, int dim, double kernel_exponent,
                               double reference_density)
    : n0_(reference_density), Z_(coordination_number(reference_lattice(dim))) {
    require(reference_density > 0.0, "many-body reference density must be positive");
    prefactor_ = 0.5 * Z_ * params.V0;
    const double scaling = params.exponents == ManyBodyExponents::Calibrated ? kernel_exponent : double(dim);
    require(scaling > 0.0, "many-body exponent scaling p must be positive, got " + std::to_string(scaling));
    b_ = 6.0 / scaling;
    a_ = 2.0 * b_;  // exactly 2b, so V*'(n0) = 0 to round-off
}

EmbeddingValue ManyBodyEnergy::evaluate(double n) const {
    const double x = n / n0_;
    const Power pb = guarded_power(x, b_);
    // a = 2b exactly, so x^a = (x^b)^2 above the guard: one pow per particle, not two.
    const Power pa = x >= kPowerGuard ? Power{pb.value * pb.value, a_ * pb.value * pb.value / x,
                                              a_ * (a_ - 1.0) * pb.value * pb.value / (x * x)}
                                      : guarded_power(x, a_);
    return {prefactor_ * (pa.value - 2.0 * pb.value), prefactor_ * (pa.first - 2.0 * pb.first) / n0_,
            prefactor_ * (pa.second - 2.0 * pb.second) / (n0_ * n0_)};
}

}  // namespace mesotherm
