#pragma once
/// @file particle_energy_jacobian.hpp
/// @brief Derivatives of the per-particle energy shares e_i, which set the dissipation weights.

#include <cstdint>
#include <vector>

#include "mesotherm/physics/conservative_potential.hpp"

namespace mesotherm {

/// de_i / dx_m and de_i / dT_m for every particle i, as a sparse list per particle: entries
/// offsets[i] .. offsets[i+1] name particle m with its D position derivatives and one
/// temperature derivative. The first entry of each particle is m = i itself.
struct ParticleEnergyJacobian {
    std::vector<std::int64_t> offsets;  ///< N + 1
    std::vector<int> particle;          ///< m per entry
    Matrix d_position;                  ///< D x entries
    Vector d_temperature;               ///< entries
};

/// Fast path: the same entries for an evaluation at the same state (@p work from
/// ConservativePotential::evaluate on @p pairs) into @p out, allocation-free once sized.
/// Particle i's entries are itself, then its neighbour-list neighbours within the potential's range.
void particle_energy_jacobian(const ConservativePotential& potential, const PairGeometry& pairs,
                              const ConservativeWorkspace& work, ParticleEnergyJacobian& out);


/// The exact derivatives of e_i = alpha(T_i) (1/2) sum_j phi_ij + beta(T_i) V*(n_i) with
/// respect to positions and temperatures. @p evaluation must come from @p potential at the
/// same (x, T) (its densities are reused).
ParticleEnergyJacobian particle_energy_jacobian(const ConservativePotential& potential, const Box& box,
                                                const NeighborList& neighbors, const ConstMatrixRef& x,
                                                const ConstVectorRef& T, const PotentialEvaluation& evaluation);

}  // namespace mesotherm
