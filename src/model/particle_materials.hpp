#pragma once
// Private: which material each particle of a System is, from ModelOptions::materials and the
// System's groups, and the per-particle arrays the physics reads (docs/materials.md).

#include <vector>

#include "mesotherm/model_options.hpp"
#include "mesotherm/system.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// Per particle of @p system: the index into @p materials of its material, or -1 for the
/// default. Throws mesotherm::Error when a particle is in two material groups or a group is missing.
std::vector<int> material_of_particles(const System& system, const std::vector<MaterialAssignment>& materials);

/// Fills (or, with no materials, clears) the per-particle arrays of @p options' potential,
/// dissipation and heat for @p system's particles; returns each particle's heat capacity.
Vector assign_particle_materials(const System& system, ModelOptions& options);

}  // namespace mesotherm
