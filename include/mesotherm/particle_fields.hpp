#pragma once
/// @file particle_fields.hpp
/// @brief Per-particle fields at one state (phase, potential energy, density, heating power,
///        strain rate), as outputs name them.

#include <string>
#include <vector>

#include "mesotherm/types.hpp"

namespace mesotherm {

/// Per-particle fields at one state, for output and analysis (each of length N).
struct ParticleFields {
    Vector pair_weight;        ///< alpha(T_i): 1 solid-like, 0 liquid-like (the phase)
    Vector potential_energy;   ///< e_i, particle i's share of E (sums to the potential energy)
    Vector density;            ///< n_i, the many-body local density
    Vector heating_power;      ///< heat into particle i: dissipative heating q_i plus conduction Q_i
    Vector strain_rate;        ///< |S_i| (Frobenius norm of the local strain-rate tensor; 0 without dissipation)
};

/// One field of ParticleFields as outputs name it (`[run] fields`, H5MD, ParaView).
struct ParticleFieldInfo {
    const char* name;                     ///< "phase", "potential_energy", ...
    const char* unit;                     ///< H5MD unit string in reduced units ("" when dimensionless)
    Vector ParticleFields::*member;       ///< where the values are
};

/// Every output field of ParticleFields: phase (the pair weight alpha), potential_energy,
/// density, heating_power, strain_rate.
const std::vector<ParticleFieldInfo>& particle_field_catalog();

/// The catalog entry named @p name, or nullptr when there is none.
const ParticleFieldInfo* find_particle_field(const std::string& name);

}  // namespace mesotherm
