#pragma once
/// @file sundials_factory.hpp
/// @brief Constructors of the SUNDIALS back ends, declared without SUNDIALS headers so that
///        src/integrators/integrator.cpp stays free of them.

#include <memory>

#include "mesotherm/integrator.hpp"

namespace mesotherm {

/// CVODE with BDF or Adams (options.method is CvodeBdf or CvodeAdams).
std::unique_ptr<Integrator> make_cvode_integrator(OdeProblem& problem, const IntegratorOptions& options,
                                                  double t0, const double* y0);
/// ARKODE ERKStep (options.method is ArkodeErk).
std::unique_ptr<Integrator> make_erkstep_integrator(OdeProblem& problem, const IntegratorOptions& options,
                                                    double t0, const double* y0);
/// ARKODE ARKStep, DIRK or IMEX (options.method is ArkodeDirk or ArkodeImex).
std::unique_ptr<Integrator> make_arkstep_integrator(OdeProblem& problem, const IntegratorOptions& options,
                                                    double t0, const double* y0);

/// What LinearSolver::Automatic means for an implicit method on @p problem (Dense up to 100
/// unknowns, Klu up to 300, Gmres above; always Gmres for a problem distributed over several
/// processes, which refuses Dense and Klu); explicit choices are returned unchanged.
LinearSolver resolve_linear_solver(LinearSolver requested, const OdeProblem& problem);

}  // namespace mesotherm
