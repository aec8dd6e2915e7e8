#pragma once
/// @file verlet.hpp
/// @brief The fixed-step velocity Verlet baseline (see verlet.cpp for the scheme).

#include <memory>

#include "mesotherm/integrator.hpp"

namespace mesotherm {

/// Velocity Verlet with step options.dt (options.method must be Verlet).
std::unique_ptr<Integrator> make_verlet_integrator(OdeProblem& problem, const IntegratorOptions& options,
                                                   double t0, const double* y0);

}  // namespace mesotherm
