#pragma once
// The benchmark crystals and physics shared by the programs in bench/: warm, slightly disordered
// 2D hex and 3D fcc crystals of about N particles, and the full model (potential, dissipation, heat).

#include <cmath>
#include <cstdint>
#include <random>

#include "mesotherm/model_options.hpp"
#include "mesotherm/system.hpp"

namespace mesotherm::bench {

/// Ostermeyer pair with linear mixing at T ~ 0.3 Tc: every term of the potential is active.
inline PotentialParams benchmark_potential() {
    PotentialParams p;
    p.pair = PairForm::Ostermeyer;
    p.mixing = MixingMode::Linear;
    p.Tc = 1.0;
    return p;
}

/// The benchmark temperature, uniform (so the LAMMPS tables describe the same potential).
inline constexpr double kBenchTemperature = 0.3;

/// Conservative forces, dissipation (eta = zeta = 1, support 2 r0) and conduction (kappa = 0.5).
inline ModelOptions benchmark_model() {
    ModelOptions o;
    o.potential = benchmark_potential();
    o.dissipation_enabled = true;
    o.dissipation.eta = 1.0;
    o.dissipation.zeta = 1.0;
    o.dissipation.radius = 2.0;
    o.heat.conductivity = 0.5;
    o.heat.radius = 1.5;
    return o;
}

/// A periodic crystal of about @p particles (hex in 2D, fcc in 3D), positions displaced by up to
/// 3% of the spacing, velocities up to 0.1, temperature kBenchTemperature; deterministic.
inline System benchmark_crystal(int dim, double particles, std::uint64_t seed = 7) {
    LatticeSpec spec;
    spec.kind = dim == 2 ? LatticeKind::Hex : LatticeKind::Fcc;
    const int cells = dim == 2 ? int(std::lround(std::sqrt(particles / 2.0))) : int(std::lround(std::cbrt(particles / 4.0)));
    spec.cells = {cells, cells, dim == 3 ? cells : 1};
    System system = System::from_lattice(spec);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int i = 0; i < system.size(); ++i)
        for (int c = 0; c < dim; ++c) {
            system.positions()(c, i) += 0.03 * unit(rng);
            system.velocities()(c, i) = 0.1 * unit(rng);
        }
    system.set_uniform_temperature(kBenchTemperature);
    return system;
}

}  // namespace mesotherm::bench
