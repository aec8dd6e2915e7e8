#pragma once
/// @file integrator.hpp
/// @brief Time integration of an OdeProblem: method and linear-solver choice, tolerances,
///        stepping (advance_to / step), statistics.
///
/// The back ends (CVODE, ARKODE, velocity Verlet) live in src/integrators/ and see the model
/// only through OdeProblem. SUNDIALS is not visible from this header.
///
/// Default linear solvers (LinearSolver::Automatic):
/// - cvode-bdf, arkode-dirk, arkode-imex: Dense for up to 100 unknowns, Klu up to 300
///   (60 particles in 2D, 42 in 3D), Gmres above: the measured crossover (docs/performance.md).
/// - cvode-adams: no linear solver; the Adams corrector uses fixed-point iteration. Any
///   explicit choice (dense, klu, gmres) switches it to Newton iteration with that solver.
/// - arkode-erk, verlet: none (explicit); an explicit choice is rejected by validate().

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "mesotherm/enum_names.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/ode_problem.hpp"

namespace mesotherm {

/// Time integration method.
enum class Method {
    CvodeBdf,    ///< CVODE, variable-order BDF (stiff), Newton iteration
    CvodeAdams,  ///< CVODE, variable-order Adams-Moulton (non-stiff)
    ArkodeErk,   ///< ARKODE ERKStep, adaptive explicit Runge-Kutta (default order 4)
    ArkodeDirk,  ///< ARKODE ARKStep, diagonally implicit RK on the full f
    ArkodeImex,  ///< ARKODE ARKStep, explicit on RhsPart::Explicit, implicit on RhsPart::Implicit
    Verlet       ///< fixed-step velocity Verlet (IntegratorOptions::verlet_scheme on dissipative dynamics)
};

/// How velocity Verlet treats velocity-dependent forces and temperatures (docs/theory.md,
/// Part III, "Velocity Verlet"). On conservative dynamics both are classic velocity Verlet,
/// bit for bit the same.
enum class VerletScheme {
    /// Two evaluations of f per step: f at a predicted state (Heun on v and T), then f at the
    /// corrected state, which the next step starts from. Second order; damping stable for
    /// h |lambda(J_vv)| < 2.
    PredictorCorrector,
    /// One evaluation per step, the scheme of explicit DPD codes (Groot & Warren 1997): f at
    /// x_new and the predicted v~ = v + lambda h a, T~ = T + lambda h T'; trapezoidal
    /// correctors; that f is reused by the next step. Second order only for lambda = 1;
    /// damping stable for h |lambda(J_vv)| < min(1/lambda, 1/|lambda - 1/2|).
    GrootWarren
};

/// Linear solver inside the Newton iteration of implicit methods.
enum class LinearSolver {
    Automatic,  ///< chosen per method and size (see the file comment)
    Dense,      ///< dense LU of the Jacobian assembled from the problem's CSR
    Klu,        ///< sparse direct LU (KLU), symbolic analysis redone only on pattern changes
    Gmres       ///< matrix-free GMRES with the problem's Jacobian-vector product
};

/// Which side GMRES applies the block preconditioner P on.
enum class PreconditionerSide {
    /// A P^-1 (right): GMRES minimises the true residual, so the Newton iteration sees corrections as
    /// exact as the linear tolerance asks even when P is approximate (one AMG V-cycle).
    Right,
    /// P^-1 A (left): GMRES tests the preconditioned residual, which an approximate P leaves inexact
    /// (CVODE then cuts its steps; docs/performance.md, "Right preconditioning").
    Left
};

/// The names of the methods (case files, `compare --methods`, Python), in the documented order.
inline constexpr EnumName<Method> method_names[] = {
    {Method::CvodeBdf, "cvode-bdf"},   {Method::CvodeAdams, "cvode-adams"}, {Method::ArkodeErk, "arkode-erk"},
    {Method::ArkodeDirk, "arkode-dirk"}, {Method::ArkodeImex, "arkode-imex"}, {Method::Verlet, "verlet"}};
/// The names of the linear solvers.
inline constexpr EnumName<LinearSolver> linear_solver_names[] = {
    {LinearSolver::Automatic, "auto"}, {LinearSolver::Dense, "dense"}, {LinearSolver::Klu, "klu"},
    {LinearSolver::Gmres, "gmres"}};
/// The names of the preconditioner sides.
inline constexpr EnumName<PreconditionerSide> preconditioner_side_names[] = {
    {PreconditionerSide::Right, "right"}, {PreconditionerSide::Left, "left"}};
/// The names of the Verlet schemes.
inline constexpr EnumName<VerletScheme> verlet_scheme_names[] = {
    {VerletScheme::PredictorCorrector, "predictor-corrector"}, {VerletScheme::GrootWarren, "groot-warren"}};

/// The name of @p method in method_names.
std::string to_string(Method method);
/// The name of @p solver in linear_solver_names.
std::string to_string(LinearSolver solver);
/// Inverse of to_string(Method); throws mesotherm::Error listing the known names.
Method parse_method(const std::string& name);
/// Inverse of to_string(LinearSolver); throws mesotherm::Error listing the known names.
LinearSolver parse_linear_solver(const std::string& name);
/// The name of @p side in preconditioner_side_names.
std::string to_string(PreconditionerSide side);
/// Inverse of to_string(PreconditionerSide); throws mesotherm::Error listing the known names.
PreconditionerSide parse_preconditioner_side(const std::string& name);
/// The name of @p scheme in verlet_scheme_names.
std::string to_string(VerletScheme scheme);
/// Inverse of to_string(VerletScheme); throws mesotherm::Error listing the known names.
VerletScheme parse_verlet_scheme(const std::string& name);

/// Everything that configures an integrator; a plain struct a case file or a host fills.
struct IntegratorOptions {
    Method method = Method::CvodeBdf;                 ///< time integration method
    LinearSolver linear_solver = LinearSolver::Automatic;  ///< for implicit methods
    double rtol = 1e-6;                               ///< relative tolerance (SUNDIALS methods)
    double atol_position = 1e-8;                      ///< absolute tolerance on the x block
    double atol_velocity = 1e-8;                      ///< absolute tolerance on the v block
    double atol_temperature = 1e-8;                   ///< absolute tolerance on the T block
    double initial_step = 0.0;                        ///< first step; 0 lets the solver estimate it
    double max_step = 0.0;                            ///< largest step; 0 means unlimited
    /// Most internal steps one advance_to() may take before failing with "too much work".
    std::int64_t max_steps = 100000;
    /// Fixed step size. Required (> 0) for verlet; for arkode-* a value > 0 switches off
    /// adaptivity (fixed-step mode); not allowed for cvode-* (must be 0).
    double dt = 0.0;
    /// Verlet only: the treatment of velocity-dependent forces and temperatures.
    VerletScheme verlet_scheme = VerletScheme::PredictorCorrector;
    /// Verlet with VerletScheme::GrootWarren only: the predictor weight lambda in [0, 1] of
    /// v~ = v + lambda h a and T~ = T + lambda h T'.
    double verlet_lambda = 0.5;
    /// ARKODE only: the implicit part (RhsPart::Implicit for arkode-imex, the full f for
    /// arkode-dirk) is linear in y, so one Newton iteration per stage suffices. The
    /// dissipative heating is quadratic in v: set this only when the model says so.
    bool implicit_is_linear = false;
    /// Gmres only: use the problem's block preconditioner (on preconditioner_side).
    bool use_preconditioner = true;
    /// Gmres only: which side the preconditioner is applied on (measured, docs/performance.md).
    PreconditionerSide preconditioner_side = PreconditionerSide::Right;
    /// Gmres only: Krylov subspace dimension (0: SUNDIALS default, 5; measured, docs/performance.md).
    int krylov_dimension = 20;
    /// Gmres only: the linear solve stops when its residual is below this fraction of the Newton
    /// iteration's tolerance (SUNDIALS' eplifac, default 0.05).
    double linear_tolerance = 0.05;
    /// true: advance_to(t) makes the solver stop exactly at t (SUNDIALS stop time), so the
    /// state is a genuine step end. false: the solver steps past t and the output is its
    /// interpolant (CVodeGetDky / ARKStepGetDky); cheaper for dense output.
    bool stop_at_output = true;

    /// Throws mesotherm::Error naming the first inconsistent option.
    void validate() const;
};

/// Work counters and timings since creation or the last reset().
struct IntegratorStats {
    std::int64_t steps = 0;                  ///< accepted internal steps
    std::int64_t failed_steps = 0;           ///< error-test plus nonlinear-convergence failures
    std::int64_t error_test_failures = 0;    ///< of which the local error estimate was too large
    std::int64_t convergence_failures = 0;   ///< of which the Newton (or fixed-point) iteration failed
    /// Trial states the problem refused (a particle beyond half the neighbour-list skin, where it
    /// cannot rebuild the list; each cuts a step); reported by the problem.
    std::int64_t refused_states = 0;
    /// Neighbour lists rebuilt at a trial state instead of refusing it; reported by the problem.
    std::int64_t trial_rebuilds = 0;
    std::int64_t rhs_evaluations = 0;        ///< evaluations of f (explicit and implicit parts)
    std::int64_t jacobian_setups = 0;        ///< Jacobian matrix evaluations
    std::int64_t preconditioner_setups = 0;  ///< preconditioner setups with new Jacobian data
    /// Setups that only rescaled the last preconditioner to a new gamma (SUNDIALS' jok).
    std::int64_t preconditioner_rescales = 0;
    std::int64_t preconditioner_solves = 0;  ///< preconditioner_solve calls
    std::int64_t newton_iterations = 0;      ///< nonlinear (Newton or fixed-point) iterations
    std::int64_t linear_iterations = 0;      ///< Krylov iterations (GMRES)
    std::int64_t jacobian_products = 0;      ///< Jacobian-vector products (GMRES)
    std::int64_t neighbor_rebuilds = 0;      ///< reported by the problem
    /// Evaluations the problem made for its own bookkeeping (energy flows at accepted steps),
    /// beyond the integrator's rhs_evaluations.
    std::int64_t model_evaluations = 0;
    std::int64_t klu_symbolic_analyses = 0;  ///< KLU symbolic factorisations (pattern changes)
    double rhs_seconds = 0.0;                ///< wall time in f
    double jacobian_seconds = 0.0;           ///< wall time in Jacobian and preconditioner setups
    /// Wall time in linear-solver setup and solve (for GMRES this includes the Jacobian-vector
    /// products and preconditioner solves done inside the Krylov iteration).
    double linear_solve_seconds = 0.0;
    double jacobian_product_seconds = 0.0;   ///< of which in Jacobian-vector products
    double preconditioner_solve_seconds = 0.0;  ///< of which in preconditioner solves
    double total_seconds = 0.0;              ///< wall time in advance_to() and step()
};

/// One line per counter, for logs and the CLI.
std::string to_string(const IntegratorStats& stats);


/// Called after every accepted internal step with its time and state (after the problem's
/// step_accepted()); throwing mesotherm::Error from it ends the integration at that step.
using StepCheck = std::function<void(double t, const double* y)>;

/// A time integrator bound to one OdeProblem (which must outlive it).
///
/// Each instance owns all its solver state (its own SUNDIALS context), so integrators on
/// different threads do not interact. The problem's step_accepted() is called after every
/// accepted internal step.
class Integrator {
public:
    virtual ~Integrator() = default;

    /// Builds the back end chosen by @p options (validated first) starting from y(t0) = y0,
    /// where y0 has problem.size() entries.
    static std::unique_ptr<Integrator> create(OdeProblem& problem, const IntegratorOptions& options,
                                              double t0, const double* y0);

    /// Integrates to @p t (>= time()); afterwards time() == t and state() is y(t): a step end
    /// when options.stop_at_output (stop time), else the solver's interpolant at t.
    /// Throws mesotherm::Error naming time, cause and the solver's return code on failure;
    /// time() and state() are then the last successful step, from which one may reset().
    virtual void advance_to(double t) = 0;
    /// Takes one internal step from where the solver stands (after an interpolated output
    /// that may be ahead of time()); afterwards time() and state() are that step's end.
    virtual void step() = 0;
    /// Time of state().
    virtual double time() const = 0;
    /// The state at time(): problem.size() values in the [x, v, T] layout.
    virtual const double* state() const = 0;
    /// Counters and timings since creation or the last reset().
    virtual IntegratorStats stats() const = 0;
    /// Restarts from y(t) = y (e.g. after the host changed the state); zeroes the statistics.
    virtual void reset(double t, const double* y) = 0;
    /// Human-readable back end, e.g. "cvode-bdf + klu" or "cvode-adams + fixed-point".
    virtual std::string description() const = 0;

    /// Watches @p flag (null: none; it must outlive its use here). Once it is true,
    /// advance_to() and step() throw StopRequested before the next step, and the SUNDIALS
    /// back ends also abandon the step under way at the next evaluation of the problem.
    virtual void set_stop_flag(const std::atomic<bool>* flag) { stop_flag_ = flag; }
    /// Installs @p check (empty: none), run after every accepted internal step.
    void set_step_check(StepCheck check) { step_check_ = std::move(check); }

protected:
    /// True when the stop flag is set and raised.
    bool stop_requested() const { return stop_flag_ != nullptr && stop_flag_->load(std::memory_order_relaxed); }
    /// Runs the step check (if any) on the accepted step (t, y).
    void check_step(double t, const double* y) const {
        if (step_check_) step_check_(t, y);
    }

private:
    const std::atomic<bool>* stop_flag_ = nullptr;
    StepCheck step_check_;
};

}  // namespace mesotherm
