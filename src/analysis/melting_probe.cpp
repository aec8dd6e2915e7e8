// probe_melting and probe_thermal: the melting temperature, melting range and latent heat the
// mixed model gives, and the continuum constants of its heat conduction (docs/theory.md,
// Part I section 5, "Melting" and "Heat").
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "mesotherm/error.hpp"
#include "mesotherm/lattice.hpp"
#include "mesotherm/physics/conduction.hpp"
#include "mesotherm/physics/density_kernel.hpp"
#include "mesotherm/physics/mixing.hpp"
#include "mesotherm/probe.hpp"

namespace mesotherm {
namespace {

/// Highest temperature the scans look at: far above every scale of the parameters.
double scan_ceiling(const PotentialParams& params) {
    return 4.0 * std::max({params.Tc, params.Tm + params.width, 1e-3});
}

/// The mixed shear modulus at r0 and temperature @p T.
double shear_at(const PotentialParams& params, int dim, double T) {
    return probe_potential(params, dim, T).shear_mix;
}

/// Temperatures to scan: a uniform grid over [0, ceiling] plus a fine one across
/// [@p lo, @p hi] (the window where alpha changes), sorted, so a narrow window costs no more
/// than a wide one.
std::vector<double> scan_temperatures(double ceiling, double lo, double hi) {
    std::vector<double> T;
    constexpr int coarse = 400, fine = 100;
    for (int k = 0; k <= coarse; ++k) T.push_back(ceiling * k / coarse);
    if (std::isfinite(lo) && std::isfinite(hi) && hi > lo)
        for (int k = 0; k <= fine; ++k) T.push_back(std::max(0.0, lo + (hi - lo) * k / fine));
    std::sort(T.begin(), T.end());
    return T;
}

/// The first T of the scan where @p below(T) turns true, refined by bisection to 1e-13 of the
/// scan's range; NaN when it never does.
template <class Predicate>
double first_crossing(const std::vector<double>& scan, const Predicate& below) {
    if (below(scan.front())) return scan.front();
    for (std::size_t k = 1; k < scan.size(); ++k) {
        double a = scan[k - 1], b = scan[k];
        if (b <= a || !below(b)) continue;
        while (b - a > 1e-13 * scan.back()) {
            const double mid = 0.5 * (a + b);
            (below(mid) ? b : a) = mid;
        }
        return 0.5 * (a + b);
    }
    return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

MeltingProperties probe_melting(const PotentialParams& params, int dim) {
    params.validate();
    MeltingProperties m;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    // Where alpha(T) leaves 1 and reaches 0, from its definition (docs/theory.md, Part I
    // section 3): a scan would only find them to the rounding of alpha near 1.
    if (params.mixing == MixingMode::FirstOrder) {
        m.solidus = params.Tm - 0.5 * params.width;
        m.liquidus = params.Tm + 0.5 * params.width;
    } else {
        m.solidus = params.mixing == MixingMode::Linear ? 0.0 : nan;
        m.liquidus = params.mixing == MixingMode::Linear ? (1.0 + kLinearCornerHalfWidth) * params.Tc : nan;
    }
    const double shear0 = shear_at(params, dim, 0.0);
    const std::vector<double> scan = scan_temperatures(scan_ceiling(params), m.solidus, m.liquidus);
    m.temperature = first_crossing(scan, [&](double T) { return shear_at(params, dim, T) < 0.5 * shear0; });
    m.melts = std::isfinite(m.temperature);
    if (!m.melts) {
        m.solidus = m.liquidus = m.spacing = m.latent_heat = nan;
        return m;
    }
    const auto alpha = [&](double T) { return pair_weight(params, T).value; };
    // The consistent closure integrates g = dE/dT = alpha'(T) (pair share - V*) (+ the
    // s'(T) part of the Ostermeyer pair, a capacity, not latent) at the configuration it
    // meets: the crystal. Across [solidus, liquidus] alpha goes 1 -> 0, so the heat
    // absorbed is e_many - e_pair of the solid at its zero-pressure spacing.
    if (!std::isfinite(m.solidus)) {  // a constant alpha and an Ostermeyer pair: no latent heat
        m.spacing = probe_potential(params, dim, m.temperature).spacing;
        m.latent_heat = 0.0;
        return m;
    }
    const ProbeResult solid = probe_potential(params, dim, std::max(m.solidus, 0.0));
    m.spacing = solid.spacing;
    const double drop = alpha(std::max(m.solidus, 0.0)) - alpha(m.liquidus);
    m.latent_heat = std::isfinite(solid.spacing) ? drop * (solid.energy_many - solid.energy_pair) : nan;
    return m;
}

ThermalProperties probe_thermal(const HeatParams& heat, double r0, int dim, double spacing) {
    heat.validate();
    require(dim == 2 || dim == 3, "probe needs dimension 2 or 3, got " + std::to_string(dim));
    require(spacing > 0.0 && std::isfinite(spacing), "probe_thermal: the spacing must be positive and finite");
    // c dT/dt = kappa sum_j Psi(r_j) (T_j - T_i) ~ kappa (1/2) sum_j Psi(r_j) (d_j . grad)^2 T;
    // on hex and fcc the sum is isotropic: (1/(2D)) sum_j Psi(r_j) r_j^2 lap T.
    const double support = heat.radius * r0;
    const Matrix neighbours = reference_neighbor_vectors(dim, support / spacing);
    double moment = 0.0;
    for (Eigen::Index k = 0; k < neighbours.cols(); ++k) {
        const double r = spacing * neighbours.col(k).norm();
        if (r < support) moment += conduction_kernel(r, support, r0) * r * r;
    }
    const double volume = dim == 2 ? 0.5 * std::sqrt(3.0) * spacing * spacing
                                   : spacing * spacing * spacing / std::sqrt(2.0);
    ThermalProperties t;
    t.diffusivity = heat.conductivity * moment / (2.0 * dim * heat.capacity);
    t.capacity_per_volume = heat.capacity / volume;
    t.conductivity = t.diffusivity * t.capacity_per_volume;
    return t;
}

}  // namespace mesotherm
