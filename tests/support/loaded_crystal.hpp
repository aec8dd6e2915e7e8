#pragma once
// The loaded crystal the load and rigid-group suites share: a slider along the bottom (held on
// x, its speed ramping up, pushed down, its temperature ramping) and a scheduled force on the
// top, under gravity; and tight integrator options for runs checked against schedules.

#include "mesotherm/integrator.hpp"
#include "mesotherm/model_options.hpp"
#include "mesotherm/system.hpp"

namespace mesotherm::testing {

/// A disordered small_spec crystal with groups "bottom" (the slider) and "top", masses 1-1.2.
System loaded_system(int dim);

/// Every term on, linear mixing; conditions[0] the slider on "bottom", conditions[1] the
/// scheduled push on "top"; gravity.
ModelOptions loaded_options(HeatClosure closure);

/// rtol 1e-8, atol 1e-10, a million steps.
IntegratorOptions tight(Method method, LinearSolver solver = LinearSolver::Automatic);

}  // namespace mesotherm::testing
