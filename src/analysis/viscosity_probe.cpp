// probe_viscosity: the continuum viscosities mu = n w eta, mu_b = n w zeta, nu = w eta / m
// of the dissipation on the perfect lattice (docs/theory.md, Part II section 3).
#include <cmath>

#include "mesotherm/error.hpp"
#include "mesotherm/physics/mixing.hpp"
#include "mesotherm/probe.hpp"

namespace mesotherm {

ViscosityProperties probe_viscosity(const PotentialParams& params, const DissipationParams& dissipation, int dim,
                                    double temperature, double mass) {
    dissipation.validate();
    require(mass > 0.0 && std::isfinite(mass), "probe_viscosity: the mass must be positive and finite");
    const ProbeResult lattice = probe_potential(params, dim, temperature);
    ViscosityProperties v;
    if (!std::isfinite(lattice.spacing)) return v;
    const double alpha = pair_weight(params, temperature).value;
    // On the perfect lattice every particle's share of the energy is the per-particle energy.
    const double share = alpha * lattice.energy_pair + (1.0 - alpha) * lattice.energy_many;
    v.weight = dissipation.weight == DissipationWeight::Unit ? params.V0 : std::abs(share);
    const double a = lattice.spacing;
    const double density = 1.0 / (dim == 2 ? 0.5 * std::sqrt(3.0) * a * a : a * a * a / std::sqrt(2.0));
    v.shear = density * v.weight * dissipation.eta;
    v.bulk = density * v.weight * dissipation.zeta;
    v.kinematic = v.weight * dissipation.eta / mass;
    return v;
}

}  // namespace mesotherm
