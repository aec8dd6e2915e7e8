#pragma once
// Test configurations shared by the suites: perfect and randomly disordered crystals.

#include <cstdint>

#include "mesotherm/lattice.hpp"
#include "mesotherm/model_options.hpp"
#include "mesotherm/system.hpp"

namespace mesotherm::testing {

/// A crystal of @p spec with every coordinate displaced uniformly in [-amplitude, amplitude]
/// times the spacing, temperatures uniform in [t_lo, t_hi], velocities uniform in
/// [-speed, speed]; deterministic for a given @p seed.
System disordered_crystal(const LatticeSpec& spec, double amplitude, std::uint64_t seed,
                          double t_lo = 0.0, double t_hi = 0.0, double speed = 0.0);

/// A small spec: hex (2D) or fcc (3D) with @p cells cells per axis and spacing 1, every axis
/// periodic or every axis free.
LatticeSpec small_spec(int dim, int cells, bool periodic);

/// Every term on at moderate strength, with radii that fit small_spec(2, 5, true): viscous
/// (eta 0.5, zeta 0.3) and conducting (0.4).
ModelOptions viscous_conducting_options();

}  // namespace mesotherm::testing
