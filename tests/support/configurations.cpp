#include "support/configurations.hpp"

#include <random>

namespace mesotherm::testing {

System disordered_crystal(const LatticeSpec& spec, double amplitude, std::uint64_t seed,
                          double t_lo, double t_hi, double speed) {
    System system = System::from_lattice(spec);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_real_distribution<double> fraction(0.0, 1.0);
    for (int i = 0; i < system.size(); ++i) {
        for (int c = 0; c < system.dim(); ++c) {
            system.positions()(c, i) += amplitude * spec.spacing * unit(rng);
            system.velocities()(c, i) = speed * unit(rng);
        }
        system.temperatures()[i] = t_lo + (t_hi - t_lo) * fraction(rng);
    }
    return system;
}

ModelOptions viscous_conducting_options() {
    ModelOptions o;
    o.potential.pair_cutoff = 1.8;
    o.potential.kernel_radius = 1.8;
    o.dissipation_enabled = true;
    o.dissipation.eta = 0.5;
    o.dissipation.zeta = 0.3;
    o.dissipation.radius = 1.7;
    o.heat.conductivity = 0.4;
    o.heat.radius = 1.6;
    return o;
}

LatticeSpec small_spec(int dim, int cells, bool periodic) {
    LatticeSpec spec;
    spec.kind = dim == 2 ? LatticeKind::Hex : LatticeKind::Fcc;
    spec.cells = {cells, cells, dim == 3 ? cells : 1};
    spec.spacing = 1.0;
    const Boundary b = periodic ? Boundary::Periodic : Boundary::Free;
    spec.boundary = {b, b, b};
    return spec;
}

}  // namespace mesotherm::testing
