#pragma once
/// @file probe.hpp
/// @brief Static properties of a potential on its perfect periodic reference lattice.

#include <string>

#include "mesotherm/physics/dissipation_params.hpp"
#include "mesotherm/physics/heat_params.hpp"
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

/// The energy of a free surface of the pure pair solid (alpha = 1) at T = 0 (docs/theory.md,
/// Part I section 5): a slab with two free surfaces, relaxed by a damped Newton minimiser on
/// the exact Hessian, against the periodic bulk of the same in-plane cell.
struct SurfaceEnergy {
    double energy = 0.0;            ///< (E_slab - E_bulk) / (2 A), relaxed: V0 / r0 (2D), V0 / r0^2 (3D)
    double unrelaxed = 0.0;         ///< the same before relaxation (cut crystal)
    double spacing = 0.0;           ///< nearest-neighbour distance of slab and bulk (zero pressure, T = 0)
    std::string plane;              ///< which lattice plane is the surface
    int particles = 0;              ///< particles in the slab
    double largest_force = 0.0;     ///< largest |F_i| left after relaxation
};

/// Surface energy of the (close-packed row) surface of the hex crystal in 2D, of the (100)
/// surface of fcc in 3D, for the pair potential of @p params at T = 0.
SurfaceEnergy probe_surface_energy(const PotentialParams& params, int dim);

/// The same for the liquid branch: the many-body energy alone (alpha = 0, what first-order
/// mixing leaves above the liquidus), on the same lattice plane at its zero-pressure spacing.
/// V* depends on the local density only and every particle of the relaxed slab can reach
/// V*(n0), so the relaxed figure is zero (docs/applications.md, "Sintering of two grains").
SurfaceEnergy probe_liquid_surface_energy(const PotentialParams& params, int dim);

/// The same for the mixed model as @p params mixes it, every particle held at @p temperature
/// (pair weight alpha(T), Ostermeyer's s(T)), at the zero-pressure spacing at that T. Inside
/// a first-order melting window it is far above alpha(T) times the pair solid's figure: a small
/// pair weight already keeps the faces from closing up to n0 (docs/applications.md, "Sintering
/// of two grains"). No bound crystal
/// at that T (no zero-pressure spacing): energy, unrelaxed and spacing are NaN.
SurfaceEnergy probe_surface_energy_at(const PotentialParams& params, int dim, double temperature);

/// Where and how the model melts, from its energy and its shear stiffness (docs/theory.md,
/// Part I section 5, "Melting"). Temperatures in V0 / k_B, energies per particle in V0.
struct MeltingProperties {
    bool melts = false;             ///< the solid's shear stiffness drops to half somewhere: otherwise NaNs
    double temperature = 0.0;       ///< where the mixed shear modulus (at r0) is half its T = 0 value
    double solidus = 0.0;           ///< highest T with the full pair weight (alpha = 1)
    double liquidus = 0.0;          ///< lowest T with no pair weight left (alpha = 0)
    double spacing = 0.0;           ///< zero-pressure spacing of the solid at the solidus
    double latent_heat = 0.0;       ///< per particle: what the consistent closure absorbs across [solidus, liquidus]
};

/// Melting temperature, melting range and latent heat of @p params on the reference lattice.
MeltingProperties probe_melting(const PotentialParams& params, int dim);

/// Continuum heat constants of the conduction model on the reference lattice at @p spacing.
struct ThermalProperties {
    double conductivity = 0.0;           ///< k = n kappa (1/(2D)) sum_j Psi(r_j) r_j^2
    double capacity_per_volume = 0.0;    ///< n c
    double diffusivity = 0.0;            ///< k / (n c) = (kappa / (2 D c)) sum_j Psi(r_j) r_j^2
};

/// The heat equation's constants for @p heat (capacity c, bond conductance kappa, radius)
/// on the reference lattice of dimension @p dim at nearest-neighbour distance @p spacing.
ThermalProperties probe_thermal(const HeatParams& heat, double r0, int dim, double spacing);

/// Continuum viscosities of the dissipation on the perfect reference lattice (docs/theory.md,
/// Part II section 3): every particle has the same strain rate in a homogeneous flow, so the
/// stress is n w (2 eta dev S + zeta tr S I).
struct ViscosityProperties {
    double weight = 0.0;      ///< w of a lattice particle: |alpha e_pair + beta e_many| or V0 (unit weight)
    double shear = 0.0;       ///< mu = n w eta (energy time per volume)
    double bulk = 0.0;        ///< mu_b = n w zeta
    double kinematic = 0.0;   ///< nu = w eta / m
};

/// Viscosities of @p dissipation with the potential @p params at uniform @p temperature, on
/// the reference lattice at the mixed model's zero-pressure spacing, for particles of @p mass.
/// No bound crystal (infinite spacing): all zero.
ViscosityProperties probe_viscosity(const PotentialParams& params, const DissipationParams& dissipation, int dim,
                                    double temperature, double mass);

}  // namespace mesotherm
