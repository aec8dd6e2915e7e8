#pragma once
/// @file backends.hpp
/// @brief The integrator back ends as one immutable table. Each back end (sundials/cvode,
///        sundials/erkstep, sundials/arkstep, verlet) lists the methods it integrates, what
///        IntegratorOptions::validate needs to know of each, and how to build one, next to its own
///        code; integrator_backends() joins those lists once into a const table that
///        Integrator::create looks the method up in. Declared without SUNDIALS headers.

#include <memory>
#include <vector>

#include "mesotherm/integrator.hpp"

namespace mesotherm {

/// How a method chooses its step size.
enum class StepControl {
    Adaptive,         ///< always adaptive: IntegratorOptions::dt must be 0 (max_step limits the step)
    AdaptiveOrFixed,  ///< adaptive, or fixed at IntegratorOptions::dt when that is > 0
    Fixed             ///< needs a fixed step IntegratorOptions::dt > 0
};

/// Builds a back end for @p options.method from y(t0) = y0 (options already validated).
using IntegratorFactory = std::unique_ptr<Integrator> (*)(OdeProblem& problem, const IntegratorOptions& options,
                                                          double t0, const double* y0);

/// What a back end says about one method it integrates.
struct IntegratorBackend {
    Method method;               ///< the method (its name: method_names)
    bool implicit;               ///< solves linear systems, so it takes a linear_solver; explicit ones only "auto"
    bool linear_implicit_part;   ///< honours IntegratorOptions::implicit_is_linear
    StepControl step_control;    ///< what IntegratorOptions::dt means
    IntegratorFactory create;    ///< builds one
};

/// The entries of each back end, defined next to it.
std::vector<IntegratorBackend> cvode_backends();
std::vector<IntegratorBackend> erkstep_backends();
std::vector<IntegratorBackend> arkstep_backends();
std::vector<IntegratorBackend> verlet_backends();

/// Every back end's entries, joined once on first use and never changed afterwards.
const std::vector<IntegratorBackend>& integrator_backends();
/// The entry of @p method; throws mesotherm::Error when no back end integrates it.
const IntegratorBackend& integrator_backend(Method method);

}  // namespace mesotherm
