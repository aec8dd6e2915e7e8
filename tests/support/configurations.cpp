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
