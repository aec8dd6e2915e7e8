#include "mesotherm/integrator.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "integrators/backends.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

// "arkode-dirk and arkode-imex": the methods that honour implicit_is_linear.
std::string methods_with_linear_implicit_part() {
    std::string text;
    std::vector<std::string> names;
    for (const IntegratorBackend& entry : integrator_backends())
        if (entry.linear_implicit_part) names.push_back(to_string(entry.method));
    for (std::size_t k = 0; k < names.size(); ++k)
        text += (k == 0 ? "" : k + 1 == names.size() ? " and " : ", ") + names[k];
    return text;
}

void require_positive_finite(double value, const char* name) {
    require(std::isfinite(value) && value > 0.0,
            fmt::format("integrator option {} must be positive and finite, got {}", name, value));
}

void require_non_negative_finite(double value, const char* name) {
    require(std::isfinite(value) && value >= 0.0,
            fmt::format("integrator option {} must be >= 0 and finite, got {}", name, value));
}

}  // namespace

std::string to_string(Method method) { return name_of(method_names, method); }
std::string to_string(LinearSolver solver) { return name_of(linear_solver_names, solver); }
Method parse_method(const std::string& name) { return parse_enum(method_names, name, "method"); }
LinearSolver parse_linear_solver(const std::string& name) {
    return parse_enum(linear_solver_names, name, "linear solver");
}
std::string to_string(PreconditionerSide side) { return name_of(preconditioner_side_names, side); }
PreconditionerSide parse_preconditioner_side(const std::string& name) {
    return parse_enum(preconditioner_side_names, name, "preconditioner side");
}
std::string to_string(VerletScheme scheme) { return name_of(verlet_scheme_names, scheme); }
VerletScheme parse_verlet_scheme(const std::string& name) {
    return parse_enum(verlet_scheme_names, name, "verlet scheme");
}
std::string to_string(RhsPart part) { return name_of(rhs_part_names, part); }
RhsPart parse_rhs_part(const std::string& name) { return parse_enum(rhs_part_names, name, "part"); }

void IntegratorOptions::validate() const {
    require_positive_finite(rtol, "rtol");
    require(rtol < 1.0, fmt::format("integrator option rtol must be < 1, got {}", rtol));
    require_positive_finite(atol_position, "atol_position");
    require_positive_finite(atol_velocity, "atol_velocity");
    require_positive_finite(atol_temperature, "atol_temperature");
    require_non_negative_finite(initial_step, "initial_step");
    require_non_negative_finite(max_step, "max_step");
    require_non_negative_finite(dt, "dt");
    require(std::isfinite(verlet_lambda) && verlet_lambda >= 0.0 && verlet_lambda <= 1.0,
            fmt::format("integrator option verlet_lambda must be in [0, 1], got {}", verlet_lambda));
    require(max_steps > 0, fmt::format("integrator option max_steps must be > 0, got {}", max_steps));
    require(krylov_dimension >= 0,
            fmt::format("integrator option krylov_dimension must be >= 0, got {}", krylov_dimension));
    require(std::isfinite(linear_tolerance) && linear_tolerance > 0.0 && linear_tolerance < 1.0,
            fmt::format("integrator option linear_tolerance must be in (0, 1), got {}", linear_tolerance));
    require(!(max_step > 0.0 && initial_step > max_step),
            fmt::format("integrator option initial_step ({}) exceeds max_step ({})", initial_step, max_step));
    const IntegratorBackend& backend = integrator_backend(method);
    if (backend.step_control == StepControl::Fixed)
        require(dt > 0.0, fmt::format("method '{}' needs a fixed step: set integrator option dt > 0", to_string(method)));
    if (backend.step_control == StepControl::Adaptive)
        require(dt == 0.0, fmt::format("method '{}' is adaptive: integrator option dt must be 0 (got {}); "
                                       "use max_step to limit the step",
                                       to_string(method), dt));
    if (!backend.implicit)
        require(linear_solver == LinearSolver::Automatic,
                fmt::format("method '{}' is explicit and solves no linear systems: linear_solver '{}' "
                            "is not allowed (use 'auto')",
                            to_string(method), to_string(linear_solver)));
    if (implicit_is_linear)
        require(backend.linear_implicit_part,
                fmt::format("integrator option implicit_is_linear applies to {} only, not '{}'",
                            methods_with_linear_implicit_part(), to_string(method)));
}

std::string to_string(const IntegratorStats& s) {
    return fmt::format(
        "steps                  {}\n"
        "failed steps           {} (error test {}, convergence {})\n"
        "refused trial states   {}\n"
        "trial-state rebuilds   {}\n"
        "rhs evaluations        {}\n"
        "jacobian setups        {}\n"
        "preconditioner setups  {}\n"
        "preconditioner rescales {}\n"
        "preconditioner solves  {}\n"
        "newton iterations      {}\n"
        "linear iterations      {}\n"
        "jacobian products      {}\n"
        "neighbor rebuilds      {}\n"
        "model evaluations      {}\n"
        "klu symbolic analyses  {}\n"
        "time rhs               {:.6f} s\n"
        "time jacobian          {:.6f} s\n"
        "time linear solve      {:.6f} s (products {:.6f} s, preconditioner solves {:.6f} s)\n"
        "time total             {:.6f} s\n",
        s.steps, s.failed_steps, s.error_test_failures, s.convergence_failures, s.refused_states, s.trial_rebuilds,
        s.rhs_evaluations, s.jacobian_setups, s.preconditioner_setups, s.preconditioner_rescales,
        s.preconditioner_solves, s.newton_iterations, s.linear_iterations, s.jacobian_products, s.neighbor_rebuilds,
        s.model_evaluations, s.klu_symbolic_analyses, s.rhs_seconds, s.jacobian_seconds, s.linear_solve_seconds,
        s.jacobian_product_seconds, s.preconditioner_solve_seconds, s.total_seconds);
}

std::unique_ptr<Integrator> Integrator::create(OdeProblem& problem, const IntegratorOptions& options,
                                               double t0, const double* y0) {
    options.validate();
    require(y0 != nullptr, "Integrator::create: initial state y0 is null");
    require(std::isfinite(t0), fmt::format("Integrator::create: initial time {} is not finite", t0));
    require(problem.size() > 0, "Integrator::create: the problem has no unknowns");
    for (std::int64_t i = 0; i < problem.size(); ++i)
        require(std::isfinite(y0[i]),
                fmt::format("Integrator::create: initial state entry {} is not finite ({})", i, y0[i]));
    return integrator_backend(options.method).create(problem, options, t0, y0);
}

}  // namespace mesotherm
