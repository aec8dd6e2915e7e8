#pragma once
/// @file term.hpp
/// @brief One physics term of the model (conservative potential, dissipation, conduction,
///        loads, kinematics, or a host's own): what it reads, what it adds, which part of the
///        explicit/implicit split each of its outputs belongs to, its Jacobian and its
///        Jacobian-vector product. The model sums terms; it knows no particular physics.
///
/// A term sees the state through a TermState (Eigen maps of x, v, T and the shared pair
/// geometry) and adds physical outputs (forces, heat rates, dE/dT, x'); the model turns them
/// into rows of y' (dividing by masses and capacities, dropping held rows). Terms never see
/// SUNDIALS. A term keeps its own workspace between calls and allocates nothing once its
/// workspace fits the current neighbour list.

#include <cstdint>

#include "mesotherm/box.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/ode_problem.hpp"
#include "mesotherm/pair_geometry.hpp"
#include "mesotherm/particle_fields.hpp"
#include "mesotherm/physics/jacobian_sink.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// The part of the explicit/implicit split one output of a term belongs to.
enum class SplitPart {
    None,      ///< the term has no such output
    Explicit,  ///< non-stiff: integrated explicitly by IMEX methods
    Implicit   ///< stiff: integrated implicitly by IMEX methods
};

/// Which part of f each output of a term belongs to: the one statement of the split. rhs,
/// Jacobian, Jacobian-vector product and preconditioner all read it.
struct TermParts {
    SplitPart force = SplitPart::None;          ///< forces F_i (rows of v')
    SplitPart heat = SplitPart::None;           ///< heat rates into particles (rows of T')
    SplitPart position_rate = SplitPart::None;  ///< x' (rows of x')
    /// True when the term adds dE/dT_i: the consistent closure divides T' by c_i + dE/dT_i, so
    /// this output goes with whichever part carries heat.
    bool temperature_gradient = false;
};

/// True when an output in @p output belongs to the requested @p part (Full takes every output).
inline bool belongs_to(SplitPart output, RhsPart part) {
    if (output == SplitPart::None) return false;
    return part == RhsPart::Full || (part == RhsPart::Explicit) == (output == SplitPart::Explicit);
}

/// Everything a term reads at one state.
struct TermState {
    double t;                       ///< time
    const Box& box;                 ///< the box (minimum image)
    ConstMatrixMap x;               ///< D x N positions
    ConstMatrixMap v;               ///< D x N velocities
    ConstVectorMap T;               ///< N temperatures
    const NeighborList& list;       ///< the neighbour list the geometry was built from
    const PairGeometry& pairs;      ///< shared pair geometry at x
    /// Particles [0, owned) are this process's own; the rest are ghost copies of another
    /// process's particles (Model::set_owned_particles). Scalar outputs (potential energy,
    /// dissipation rate) sum over the owned ones only; per-particle outputs cover all N.
    int owned;
};

/// Outputs a term adds to (zeroed by the model before the first term). The same struct carries
/// directional derivatives in apply_jacobian().
struct TermOutputs {
    MatrixMap force;                 ///< D x N forces F_i
    VectorMap heat;                  ///< N heat rates into each particle
    VectorMap temperature_gradient;  ///< N: dE/dT_i of the potential energy
    MatrixMap position_rate;         ///< D x N: x'
    double potential_energy = 0.0;   ///< the term's share of the potential energy
    double dissipation_rate = 0.0;   ///< the term's share of D (mechanical power lost is 2 D)
};

/// A direction (dx, dv, dT) for a Jacobian-vector product.
struct TermDirection {
    ConstMatrixMap dx;  ///< D x N
    ConstMatrixMap dv;  ///< D x N
    ConstVectorMap dT;  ///< N
};

/// One physics term. Terms are evaluated in the order they were added to the model; a term
/// may read the results of a term added before it at the same state (say so in reads()).
class Term {
public:
    virtual ~Term() = default;

    /// A short name for messages and statistics ("conservative", "dissipation", ...).
    virtual const char* name() const = 0;
    /// Which part of the split each output belongs to.
    virtual TermParts parts() const = 0;
    /// The largest distance over which the term couples particles (0: none). The model's
    /// neighbour list covers the largest range of its terms.
    virtual double range() const { return 0.0; }
    /// True when the term reads @p other's results at the same state (so @p other is
    /// evaluated whenever this term is).
    virtual bool reads(const Term& /*other*/) const { return false; }
    /// True when the term's outputs depend on the velocities.
    virtual bool depends_on_velocity() const { return false; }
    /// The power its forces put into the owned particles at @p state when they come from
    /// outside the system (external loads: the energy budget's external work); 0 for forces
    /// that are part of the system's own energy or dissipation. Called after evaluate().
    virtual double external_power(const TermState& /*state*/) const { return 0.0; }
    /// Fills the per-particle output fields the term knows (each of length N) at @p state, the
    /// state of its last evaluate(); the model fills heating_power itself.
    virtual void fill_fields(const TermState& /*state*/, ParticleFields& /*fields*/) const {}

    /// Adds the term's outputs at @p state to @p out.
    virtual void evaluate(const TermState& state, TermOutputs& out) = 0;
    /// Adds d(output_i)/d(var_j) blocks at @p state: Force, Heat and TemperatureGradient rows
    /// as in JacobianSink, PositionRate rows for x'. Called after evaluate() at the same state.
    virtual void add_jacobian(const TermState& state, JacobianSink& sink) = 0;
    /// Adds the directional derivative of every output along @p direction to @p d (no matrix).
    /// Called after evaluate() at the same state.
    virtual void apply_jacobian(const TermState& state, const TermDirection& direction, TermOutputs& d) = 0;
};

}  // namespace mesotherm
