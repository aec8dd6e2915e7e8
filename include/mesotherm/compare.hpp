#pragma once
/// @file compare.hpp
/// @brief Comparing integrators and tolerances on one case: every method at every tolerance
///        against a tight reference, timed, with its work counters and errors (work-precision).
///
/// @code
/// mesotherm::CompareOptions options;
/// options.reference_cache = "reference.h5";
/// auto result = mesotherm::compare_integrators(system, model, base, 1.0,
///                                              {"cvode-bdf", "arkode-imex:gmres", "verlet:dt=1e-3"},
///                                              {1e-4, 1e-6, 1e-8}, options);
/// mesotherm::write_comparison_csv(result, "compare.csv");
/// @endcode
///
/// See docs/comparing.md for the meaning of every column and how to read the diagram.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mesotherm/integrator.hpp"
#include "mesotherm/model_options.hpp"
#include "mesotherm/system.hpp"

namespace mesotherm {

/// A parsed method spec `method[:solver][:dt=X]`, e.g. "cvode-bdf:klu" or "verlet:dt=1e-3".
/// The parts after the method may come in either order, each at most once; no commas.
struct MethodSpec {
    std::string text;                                       ///< the spec as given (trimmed)
    Method method = Method::CvodeBdf;                       ///< integration method
    LinearSolver linear_solver = LinearSolver::Automatic;   ///< Automatic when not given
    double dt = 0.0;                                        ///< fixed step; 0 when not given

    /// True when the run has a fixed step (dt given, or verlet): it is run once, whatever the
    /// tolerances, because a fixed-step run ignores rtol.
    bool fixed_step() const { return dt > 0.0 || method == Method::Verlet; }
};

/// Parses @p text as `method[:solver][:dt=X]`. Throws mesotherm::Error naming the spec and
/// the bad part (unknown method or solver, repeated part, dt not a positive number, a solver
/// on an explicit method, dt on a cvode method).
MethodSpec parse_method_spec(const std::string& text);

/// @p base with the method, linear solver and dt of @p spec. Without dt in the spec, dt is 0,
/// except for verlet, which keeps base.dt. Throws mesotherm::Error naming the spec when the
/// result does not validate (e.g. verlet with no dt anywhere).
IntegratorOptions apply_method_spec(const MethodSpec& spec, const IntegratorOptions& base);

/// One timed run of one method spec at one tolerance.
struct RunRecord {
    std::string method;              ///< the method spec as given, e.g. "cvode-bdf:klu"
    double rtol = 0.0;               ///< relative tolerance; NaN for fixed-step runs (ignored)
    double dt = 0.0;                 ///< fixed step, 0 for adaptive runs
    bool ok = false;                 ///< false: the run failed (see message)
    std::string message;             ///< the error of a failed run, empty when ok
    double wall_seconds = 0.0;       ///< wall time of advance_to(t_end) (smallest over repeats)
    std::int64_t steps = 0;          ///< accepted steps
    std::int64_t failed_steps = 0;   ///< error-test plus convergence failures
    std::int64_t rhs_evaluations = 0;    ///< evaluations of f (IntegratorStats::rhs_evaluations)
    std::int64_t jacobian_setups = 0;    ///< Jacobian evaluations (IntegratorStats::jacobian_setups)
    std::int64_t newton_iterations = 0;  ///< nonlinear iterations (IntegratorStats::newton_iterations)
    std::int64_t linear_iterations = 0;  ///< Krylov iterations (IntegratorStats::linear_iterations)
    /// Errors at t_end against the reference: RMS over particles of |difference| divided by
    /// the RMS of the reference's values (absolute when that RMS is below 1e-12). NaN when failed.
    double position_error = 0.0;
    double velocity_error = 0.0;     ///< see position_error
    double temperature_error = 0.0;  ///< see position_error
    /// |H(t_end) - H(0) - supplied energy| (EnergyFlows::supplied()); NaN when failed.
    double energy_error = 0.0;
};

/// Options of compare_integrators.
struct CompareOptions {
    /// Relative tolerance of the cvode-bdf reference run (absolute tolerances scaled alike).
    double reference_rtol = 1e-10;
    /// Step limit of the reference run (one advance_to to t_end).
    std::int64_t reference_max_steps = 10000000;
    /// Optional file caching the reference final state (a one-frame checkpoint, see
    /// io/checkpoint.hpp). Used when its key matches reference_key(); otherwise the reference
    /// is computed and the file (re)written. Empty: no cache.
    std::string reference_cache;
    /// Each run is repeated this often and the smallest wall time kept (timing noise).
    int repeats = 1;
    /// Called after every run (progress reports); may be empty.
    std::function<void(const RunRecord&)> on_run;
};

/// The reference run's final state and energy budget.
struct ReferenceState {
    Matrix x;                        ///< positions at t_end, D x N
    Matrix v;                        ///< velocities at t_end, D x N
    Vector T;                        ///< temperatures at t_end, N
    double energy_initial = 0.0;     ///< H(0)
    double energy_final = 0.0;       ///< H(t_end)
    double supplied = 0.0;           ///< supplied energy over [0, t_end]
    double wall_seconds = 0.0;       ///< wall time of the computation (also when read from cache)
    std::int64_t steps = 0;          ///< accepted steps of the reference run
};

/// Everything a comparison produced.
struct ComparisonResult {
    double t_end = 0.0;                 ///< end time of every run
    double reference_rtol = 0.0;        ///< tolerance of the reference
    std::string reference_key;          ///< key of the reference inputs (16 hex digits)
    bool reference_from_cache = false;  ///< true: read from CompareOptions::reference_cache
    int reference_computations = 0;     ///< reference integrations done by this call (0 or 1)
    ReferenceState reference;           ///< the reference solution
    std::vector<RunRecord> runs;        ///< one per (method, rtol), fixed-step specs once
};

/// The options of the reference run: cvode-bdf, automatic solver, rtol = @p reference_rtol and
/// every absolute tolerance scaled by reference_rtol / base.rtol; the other options of @p base kept.
IntegratorOptions reference_integrator_options(const IntegratorOptions& base, const CompareOptions& options);

/// FNV-1a 64-bit hash (16 hex digits) of everything that determines the reference solution:
/// the system (box, groups, masses, x, v, T), every field of @p model, the reference
/// integrator options and @p t_end. Bit-exact: any change of an input changes the key.
std::string reference_key(const System& system, const ModelOptions& model, const IntegratorOptions& reference,
                          double t_end);

/// Runs the reference once (or reads it from the cache), then every spec of @p methods at
/// every tolerance of @p rtols (absolute tolerances scaled by rtol / base.rtol; fixed-step
/// specs once), each on a fresh Simulation. A run that throws mesotherm::Error or ends with a
/// non-finite state is recorded as failed; the comparison goes on. Throws mesotherm::Error on
/// bad input (a bad spec, no methods, a non-positive tolerance or t_end), when the reference
/// itself fails, or when the cache file exists but is not a comparison reference.
ComparisonResult compare_integrators(const System& system, const ModelOptions& model, const IntegratorOptions& base,
                                     double t_end, const std::vector<std::string>& methods,
                                     const std::vector<double>& rtols, const CompareOptions& options = {});

/// The CSV header (column names, comma separated, no newline).
std::string comparison_csv_header();

/// Writes @p result as CSV to @p path: the header, then one row per run. Throws
/// mesotherm::Error naming the file when it cannot be written.
void write_comparison_csv(const ComparisonResult& result, const std::string& path);

}  // namespace mesotherm
