#pragma once
// A check the wall suites make of their configurations: each wall reaches some particle, so
// the Jacobian and energy checks of the model test every wall.

#include "mesotherm/model_options.hpp"
#include "mesotherm/system.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm::testing {

/// Leaving out any one of @p options.walls changes the forces at @p y by more than 1e-3.
void expect_each_wall_acts(const System& system, const ModelOptions& options, const Vector& y);

}  // namespace mesotherm::testing
