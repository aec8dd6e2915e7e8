#pragma once
/// @file probe.hpp
/// @brief Static properties of a potential on its perfect periodic reference lattice.

#include "mesotherm/physics/potential_params.hpp"

namespace mesotherm {

/// What `mesotherm probe` reports, per particle and at uniform temperature.
struct ProbeResult {
    double temperature = 0.0;      ///< the uniform temperature probed at
    double spacing = 0.0;          ///< zero-pressure nearest-neighbour distance of the mixed model
    double energy_pair = 0.0;      ///< pair energy per particle at that spacing (unweighted)
    double energy_many = 0.0;      ///< many-body energy per particle at that spacing (unweighted)
    double kernel_exponent = 0.0;  ///< p = -d ln n / d ln(spacing) at r0
    double bulk_pair = 0.0, bulk_many = 0.0, bulk_mix = 0.0;    ///< affine bulk moduli
    double shear_pair = 0.0, shear_many = 0.0, shear_mix = 0.0; ///< affine shear moduli
};

/// @var mesotherm::ProbeResult::bulk_pair
/// Affine bulk modulus of the pair energy alone (energy per volume, V0 / r0^D).
/// @var mesotherm::ProbeResult::bulk_many
/// Affine bulk modulus of the many-body energy alone (energy per volume, V0 / r0^D).
/// @var mesotherm::ProbeResult::bulk_mix
/// Affine bulk modulus of the mixed model: alpha(T) bulk_pair + (1 - alpha(T)) bulk_many.
/// @var mesotherm::ProbeResult::shear_pair
/// Affine shear modulus of the pair energy alone (energy per volume, V0 / r0^D).
/// @var mesotherm::ProbeResult::shear_many
/// Affine shear modulus of the many-body energy alone (energy per volume, V0 / r0^D).
/// @var mesotherm::ProbeResult::shear_mix
/// Affine shear modulus of the mixed model: alpha(T) shear_pair + (1 - alpha(T)) shear_many.

/// Probes @p params on the D-dimensional reference lattice (hex in 2D, fcc in 3D) at
/// uniform temperature @p temperature. Moduli are affine (homogeneous strain, no relaxation),
/// evaluated at spacing r0 (the reference state, where n = n0).
ProbeResult probe_potential(const PotentialParams& params, int dim, double temperature);

}  // namespace mesotherm
