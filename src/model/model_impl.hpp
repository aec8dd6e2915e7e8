#pragma once
// Internal state of mesotherm::Model, shared by its translation units.

#include <Eigen/SparseCore>
#include <array>
#include <atomic>
#include <limits>
#include <memory>
#include <vector>

#include "linear/block_solver.hpp"
#include "model/neighbourhoods.hpp"
#include "model/rigid_bodies.hpp"
#include "mesotherm/model.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/pair_geometry.hpp"
#include "mesotherm/term.hpp"
#include "mesotherm/term_factory.hpp"

namespace mesotherm {

/// Rates of the boundary flows at one state (see EnergyFlows).
struct FlowRates {
    double dissipated = 0.0, reservoir = 0.0, prescribed = 0.0, external = 0.0, closure = 0.0;
};

/// The outputs every term adds to, for one state (or, for products, one direction).
struct OutputBuffers {
    Matrix force;           // D x N
    Matrix position_rate;   // D x N
    Vector heat;            // N
    Vector gradient;        // N: dE/dT
    double potential_energy = 0.0;
    double dissipation_rate = 0.0;

    void reset(int dim, int particles);
};

/// Which outputs of one term enter the derivative of a part (the Jacobian and the product read the same).
struct DerivativeChannels {
    bool force = false, heat = false, gradient = false, position = false;
    bool any() const { return force || heat || gradient || position; }
};


struct Model::Impl {
    Impl(const System& system, const ModelOptions& options, const std::vector<TermFactory>& host_terms,
         std::vector<int> ids);

    System system;
    ModelOptions options;
    StateLayout layout;
    int owned = 0;                        // particles [0, owned) count in sums (Model::set_owned_particles)
    std::vector<int> particle_ids;        // the ids messages name and term factories see

    // Terms, in evaluation order, and which of them each part evaluates.
    std::vector<std::unique_ptr<Term>> terms;
    std::array<std::vector<char>, 3> evaluated_for;   // indexed by RhsPart
    std::array<bool, 3> heat_in_part{};               // some term's heat belongs to the part
    bool velocity_feeds_only_kinematics = true;       // velocities reach no output but x'


    NeighborList neighbors;
    PairGeometryBuffer geometry;
    double range = 0.0;                     // largest interaction range of the terms
    double displacement_at_last_step = 0.0; // max displacement since the build, at the last accepted step

    // Group conditions: rows the boundary holds.
    // The condition (index into options.conditions) prescribing each velocity component
    // (entry i * D + a) and each temperature; -1: free. A later condition overrides an earlier one.
    std::vector<int> velocity_holder;     // D x N
    std::vector<int> temperature_holder;  // N
    bool held_component(int i, int axis) const { return velocity_holder[std::size_t(i) * layout.dim + axis] >= 0; }
    bool held_temperature(int i) const { return temperature_holder[std::size_t(i)] >= 0; }
    /// d/dt of the prescribed velocity component (i, axis) at @p t (it must be held).
    // set_schedule_interval(): at its ends a held rate is the interval's (its midpoint's).
    double schedule_from = std::numeric_limits<double>::quiet_NaN();
    double schedule_to = std::numeric_limits<double>::quiet_NaN();
    double schedule_time(double t) const {
        return t == schedule_from || t == schedule_to ? 0.5 * (schedule_from + schedule_to) : t;
    }
    double held_velocity_rate(int i, int axis, double t) const {
        return options.conditions[velocity_holder[std::size_t(i) * layout.dim + axis]]
            .velocity_rate_at(schedule_time(t))[axis];
    }
    /// d/dt of the prescribed temperature of particle @p i at @p t (it must be held).
    double held_temperature_rate(int i, double t) const {
        return options.conditions[temperature_holder[std::size_t(i)]].temperature_rate_at(schedule_time(t));
    }
    RigidBodies rigid;                    // the rigid groups (their axes are free, not held)
    Vector capacity;                      // c_i
    Vector effective_capacity;            // c_i, or c_i + dE/dT_i (consistent closure), at the evaluated state

    // The last evaluation: its key and outputs. Evaluation is a pure function of the key.
    OutputBuffers outputs;
    OutputBuffers discard;                // outputs of a part other than the one evaluated
    std::vector<double> evaluated_state;
    double evaluated_time = 0.0;
    int evaluated_part = -1;              // RhsPart, -1: nothing evaluated
    std::int64_t evaluated_build = -1;    // neighbour build the evaluation used
    // Energy scalars of the last completed full evaluation, at evaluated_state: an evaluation
    // abandoned on a stop leaves both, so the checkpoint after a stop needs no evaluation.
    struct FullEvaluationEnergy {
        bool valid = false;
        double potential_energy = 0.0;
        double dissipation_rate = 0.0;
    } last_full;
    // The same for the last accepted step (an integrator stopped mid-step stands there).
    FullEvaluationEnergy accepted;
    std::vector<double> accepted_state;
    double accepted_time = 0.0;
    std::int64_t accepted_build = -1;
    OutputBuffers products;               // directional derivatives

    ModelCounters counters;
    const std::atomic<bool>* stop_flag = nullptr;  // see Model::set_stop_flag

    // Jacobian.
    CsrMatrix pattern;                    // the one copy of the pattern; its values stay empty
    Neighbourhoods hoods;                 // two hops: the particles each v and T row of the pattern couples to
    std::int64_t hoods_built_at = -1;     // neighbour build count the hoods belong to
    std::int64_t pattern_built_at = -1;   // neighbour build count the pattern belongs to
    std::vector<double> cached_values;    // the Jacobian at (jacobian_time, jacobian_state), for jacobian() and the preconditioner
    Matrix force_scale;                   // D x N row scales of the last assembly (0: held component)
    Vector heat_scale, gradient_scale;    // N row scales of the last assembly
    std::vector<double> jacobian_state;
    double jacobian_time = 0.0;
    int jacobian_part = -1;
    std::int64_t jacobian_build = -1;

    CsrMatrix velocity_block, temperature_block;   // I - gamma J_vv and I - gamma J_TT, on their hoods
    std::int64_t blocks_built_at = -1;              // neighbour build count their patterns belong to
    // The blocks' neighbourhoods: two list hops for exact blocks; for a compact velocity block the
    // particles sharing a compact stencil, and one list hop for the temperatures.
    Neighbourhoods velocity_hoods, temperature_hoods;
    std::vector<char> compact_members;             // per pair-geometry entry: in the compact stencil (fixed per build)
    std::vector<double> component_scratch;         // one velocity component in and out, for a scalar block
    // Made at the first preconditioner setup (an AMG solver starts MPI, see linear/mpi_runtime.hpp).
    std::unique_ptr<BlockSolverBackend> velocity_solver, temperature_solver;
    double preconditioner_gamma = 0.0;     // coupling of the x block to z_v (0 when x' = v is not in the part)
    double blocks_gamma = 0.0;             // the gamma the blocks hold, 0: none set up
    int blocks_part = -1;                  // the RhsPart they are for

    EnergyFlows flows;
    FlowRates last_rates;
    double last_flow_time = 0.0;

    /// Appends @p term (the constructor builds the list and the plan once afterwards).
    void register_term(std::unique_ptr<Term> term);
    /// Appends a host's @p term: grows the neighbour range, rebuilds the list and the plan.
    void add_term(std::unique_ptr<Term> term);
    /// The term @p factory builds for this model's particles (null: none).
    std::unique_ptr<Term> build_term(const TermFactory& factory) const;
    /// Which terms each part evaluates (after adding terms).
    void plan_evaluation();
    /// The terms' view of state @p y (after evaluate() at y).
    TermState state_at(double t, const double* y) const;
    /// Evaluates every term @p part needs at (t, y) into outputs, unless that is the last
    /// evaluation already. Throws mesotherm::Error for a non-finite state or one that moved
    /// beyond the neighbour list's skin.
    /// With @p may_stop, a raised stop flag abandons the evaluation between terms (StopRequested).
    void evaluate(double t, const double* y, RhsPart part, bool may_stop = false);
    /// Throws StopRequested when the stop flag is raised.
    void throw_if_stop_requested() const;
    /// True when last_full holds the energy of (t, y).
    bool at_last_full_evaluation(double t, const double* y) const;
    /// Keeps the energy of the accepted step (t, evaluated_state) for a stop mid-step.
    void remember_accepted_step(double t);
    /// True when `accepted` holds the energy of (t, y).
    bool at_accepted_step(double t, const double* y) const;
    /// Kinetic, potential and thermal energy and the dissipation rate at (t, y).
    EnergyParts energy_parts(double t, const double* y);
    /// True when block @p block of @p y equals that of the last evaluation.
    bool same_block(const double* y, Block block) const;
    /// Re-evaluates only the velocity-dependent terms (they feed x' alone) for new velocities.
    void refresh_velocity_terms(double t, const double* y, RhsPart part);
    /// TermOutputs of term @p k for @p part: its outputs in the part go to @p target, the rest to discard.
    TermOutputs outputs_for(const Term& term, RhsPart part, OutputBuffers& target);
    /// Effective capacities for the evaluated gradient (throws naming a non-positive one).
    void update_capacities();
    /// Boundary flow rates at state y (evaluates the terms).
    FlowRates flow_rates(double t, const double* y);
    /// Rebuilds the neighbour list when the next step could carry a particle beyond half the skin.
    void update_neighbors_between_steps(const double* y);
    /// The outputs of @p term whose derivatives belong to @p part.
    DerivativeChannels derivative_channels(const Term& term, RhsPart part) const;
    /// Builds the two-hop Jacobian pattern for the current neighbour list.
    void rebuild_pattern();
    /// The two-hop neighbourhoods for the current neighbour list (rebuilt when the list was).
    const Neighbourhoods& current_hoods();
    /// The pattern for the current neighbour list (rebuilt when the list was).
    const CsrMatrix& current_pattern();
    /// Row scales of d y'/d y for the evaluated state: 1/m_i, 1/c_i, -P_i/c_i^2 (0 for held rows).
    void update_row_scales();
    /// Builds the blocks' neighbourhoods (and compact members) for the current neighbour list and,
    /// where they changed, the blocks' patterns; true when the patterns stayed the same (the
    /// blocks' values are then still those of their Jacobian data). Compact members and the
    /// temperature pairs are those within their radii at the list's build positions.
    bool rebuild_block_patterns();
    /// Unknowns per particle of the velocity block: D, or 1 for VelocityBlock::Scalar.
    int velocity_block_width() const;
    /// Fills velocity_block and temperature_block with I - gamma J_vv and I - gamma J_TT of @p part at (t, y).
    void assemble_blocks(double t, const double* y, double gamma, RhsPart part);
    /// The coupling of the x block to z_v: gamma when x' = v belongs to @p part, else 0.
    double position_coupling(double gamma, RhsPart part) const;
    /// Factorises the preconditioner's blocks, which now hold I - gamma J for @p part.
    void factor_blocks(double gamma, RhsPart part);
    /// Has every term f_part needs add its Jacobian blocks at (t, y) (after evaluate) to @p sink,
    /// setting @p on (the sink's channel switches) to that term's channels first.
    void add_term_jacobians(double t, const double* y, RhsPart part, DerivativeChannels& on, JacobianSink& sink);
    /// Copies each rigid body's leader rows (its axes' v rows) into its other members' rows.
    void copy_rigid_rows(const CsrMatrix& pat, double* values) const;
    /// Writes the Jacobian of f_part at (t, y) into @p values (entries of the pattern).
    void assemble_into(double t, const double* y, RhsPart part, double* values);
    /// The Jacobian values of f_part at (t, y), cached (reused when the same point is asked again).
    const std::vector<double>& assemble(double t, const double* y, RhsPart part);
};

}  // namespace mesotherm
