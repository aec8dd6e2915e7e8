#pragma once
/// @file ode_problem.hpp
/// @brief What an integrator back end sees of the model: y' = f(t, y), its explicit/implicit
///        split, its Jacobian (CSR) and Jacobian-vector product, a block preconditioner and
///        the energy. Back ends know nothing of particular potentials.

#include <cstdint>
#include <string>

#include "mesotherm/enum_names.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/sparse.hpp"
#include "mesotherm/state_layout.hpp"

namespace mesotherm {

class Communicator;

/// Which part of f a Jacobian or product refers to.
enum class RhsPart {
    Full,      ///< f = f_explicit + f_implicit
    Explicit,  ///< non-stiff part (for the model: conservative forces and loads)
    Implicit   ///< stiff part (for the model: dissipation, heating, conduction, kinematics)
};

/// The names of the parts (Python's `part=` arguments, `mesotherm check`).
inline constexpr EnumName<RhsPart> rhs_part_names[] = {
    {RhsPart::Full, "full"}, {RhsPart::Explicit, "explicit"}, {RhsPart::Implicit, "implicit"}};
/// The name of @p part in rhs_part_names.
std::string to_string(RhsPart part);
/// The value named @p name in rhs_part_names; throws mesotherm::Error listing the known names.
RhsPart parse_rhs_part(const std::string& name);

/// A first-order system y' = f(t, y) on the state layout [x, v, T].
///
/// Evaluation methods may throw mesotherm::Error; back ends catch it at the C boundary and
/// turn it into a SUNDIALS error code (recoverable where the step can be retried smaller).
class OdeProblem {
public:
    virtual ~OdeProblem() = default;

    /// The block layout of y.
    virtual StateLayout layout() const = 0;
    /// Number of unknowns, layout().size().
    std::int64_t size() const { return layout().size(); }
    /// The communicator over which the state is distributed (this process holds layout() of
    /// it), or null for a problem on one process (the default).
    virtual const Communicator* communicator() const { return nullptr; }
    /// Unknowns over all processes (size() on one process).
    virtual std::int64_t global_size() const { return size(); }

    /// ydot = f_part(t, y).
    virtual void rhs(double t, const double* y, double* ydot, RhsPart part) = 0;

    /// Writes the Jacobian d f_part / dy at (t, y) into @p jac. The pattern is rebuilt only
    /// when pattern_version() changed since the last call with this matrix; otherwise only
    /// values are overwritten and the pattern arrays are untouched.
    virtual void jacobian(double t, const double* y, RhsPart part, CsrMatrix& jac) = 0;
    /// Jv = (d f_part / dy)(t, y) v without forming the matrix.
    virtual void jacobian_times_vector(double t, const double* y, const double* v, double* jv,
                                       RhsPart part) = 0;
    /// Increments whenever the sparsity pattern of the Jacobian changes (neighbour rebuild).
    virtual std::int64_t pattern_version() const = 0;

    /// Optional fast path for sparse direct solvers, which then hold no copy of the Jacobian:
    /// the pattern of jacobian() for the current pattern_version() (row starts and columns,
    /// every diagonal entry included; values unused), or null when the problem has none.
    virtual const CsrMatrix* jacobian_pattern() { return nullptr; }
    /// With a jacobian_pattern(): writes d f_part / dy at (t, y) into values[k] for entry k
    /// of that pattern (pattern.nonzeros() values).
    virtual void jacobian_values(double /*t*/, const double* /*y*/, RhsPart /*part*/, double* /*values*/) {
        throw InternalError("jacobian_values() called on a problem without a jacobian_pattern()");
    }

    /// Prepares a solve of (I - gamma J_part) z = r, with J_part approximated by its exact
    /// velocity-velocity and temperature-temperature blocks (x block: identity coupling).
    virtual void preconditioner_setup(double t, const double* y, double gamma, RhsPart part) = 0;
    /// Turns the preconditioner of the last preconditioner_setup for @p part into the one for
    /// @p gamma, keeping its Jacobian data (SUNDIALS allows it while that data is recent: its
    /// `jok`), which skips the assembly. False when the problem cannot (then the integrator
    /// calls preconditioner_setup); the default cannot.
    virtual bool preconditioner_rescale(double /*gamma*/, RhsPart /*part*/) { return false; }
    /// z = P^-1 r for the preconditioner set up last.
    virtual void preconditioner_solve(const double* r, double* z) = 0;

    /// Called by a back end after every accepted internal step, with the state it will
    /// continue from: the model may update neighbour lists here. Exception: velocity Verlet's
    /// one-evaluation scheme (VerletScheme::GrootWarren) passes the state it last evaluated f
    /// at (the step's positions with the predicted velocities and temperatures), so that
    /// bookkeeping at this state reuses that evaluation instead of making a second one.
    virtual void step_accepted(double t, const double* y) = 0;

    /// Total energy H(y) = kinetic + potential + thermal, for conservation checks.
    virtual double energy(double t, const double* y) = 0;

    /// Work counters that the model keeps (copied into the integrator statistics).
    virtual std::int64_t neighbor_rebuilds() const { return 0; }
    /// Trial states refused because a particle moved beyond half the neighbour-list skin.
    virtual std::int64_t refused_states() const { return 0; }
    /// Neighbour lists rebuilt at a trial state that had moved beyond half the skin.
    virtual std::int64_t trial_rebuilds() const { return 0; }
    /// Evaluations the problem made for its own bookkeeping (e.g. energy flows in step_accepted).
    virtual std::int64_t model_evaluations() const { return 0; }
    /// True when the velocity rows of f depend on positions (and constant temperatures) alone
    /// and the temperature rows vanish: velocity Verlet then needs one evaluation per step.
    virtual bool conservative_dynamics() const { return false; }
};

}  // namespace mesotherm
