#pragma once
/// @file particle_model.hpp
/// @brief The model as a host sees it, on one process or many: one interface that the serial
///        Model and the DistributedModel both implement, so that Simulation, the run loop, the
///        blow-up detector and Python never ask which one they hold (as LAMMPS' Comm serves a
///        serial run and mfem's ParMesh is a Mesh).

#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "mesotherm/model_options.hpp"
#include "mesotherm/ode_problem.hpp"
#include "mesotherm/particle_fields.hpp"
#include "mesotherm/system.hpp"
#include "mesotherm/term_factory.hpp"

namespace mesotherm {

class Communicator;

/// The parts of the total energy H = kinetic + potential + thermal at one state.
struct EnergyParts {
    double kinetic = 0.0;            ///< sum_i m_i |v_i|^2 / 2
    double potential = 0.0;          ///< conservative energy E(x, T): pair plus many-body, mixed
    double thermal = 0.0;            ///< sum_i c_i T_i
    double dissipation_rate = 0.0;   ///< D (the mechanical power lost is 2 D)
    /// H = kinetic + potential + thermal.
    double total() const { return kinetic + potential + thermal; }
};

/// Energy that entered or left through the boundaries since the start, integrated over the
/// accepted steps with the trapezoidal rule (see docs/theory.md, "Energy budget").
struct EnergyFlows {
    double dissipated = 0.0;         ///< integral of 2 D: mechanical energy turned into heat
    double reservoir_heat = 0.0;     ///< heat put in by held-temperature groups (negative: removed)
    double prescribed_work = 0.0;    ///< work done by the holders of held-velocity groups
    double external_work = 0.0;      ///< work of external forces on free particles
    /// Energy the paper closure creates with a temperature-dependent potential: the integral of
    /// sum_i (dE/dT_i) dT_i/dt (zero with the consistent closure; docs/theory.md, Part II section 7).
    double closure_defect = 0.0;
    /// Energy put in through the boundaries: reservoir heat + prescribed work + external work
    /// (H(t) - H(0) should equal it).
    double supplied() const { return reservoir_heat + prescribed_work + external_work; }
};

/// Total force and heating power on this process's particles, with the velocities of the
/// state they belong to (no gather; see local_loads).
struct ParticleLoads {
    Matrix force;      ///< D x n: the total force on each particle from the rest of the system
    Vector heating;    ///< n: heat flowing into each particle per unit time (its heating_power)
    Matrix velocity;   ///< D x n: the velocities of that state
};

/// The model of a whole System on the processes of a communicator (one process: the serial
/// Model). This process's part of the state holds the particles of particle_ids(), in that
/// order; methods that say "collective" must be called by every process in the same order.
/// Whole-system results (gather, particle_fields, total_forces) come back on the root
/// (is_root(): rank 0, or the only process) and are empty elsewhere.
class ParticleModel : public OdeProblem {
public:
    /// The whole system the model was built from (the same on every process).
    virtual const System& system() const = 0;
    /// The options the model was built with.
    virtual const ModelOptions& options() const = 0;
    /// Particle ids (columns of system()) of this process's part of the state, in state order.
    virtual const std::vector<int>& particle_ids() const = 0;
    /// True on the process that writes files and prints.
    bool is_root() const;

    /// This process's part of the starting state (held velocities and temperatures applied).
    virtual Vector initial_state() const = 0;
    /// This process's part of the whole state @p whole (N (2 D + 1) values, particle-id order).
    virtual Vector local_part(const double* whole) const = 0;
    /// The whole state, in particle-id order, on the root, from this process's part @p y. Collective.
    virtual Vector gather(const double* y) const = 0;

    /// Adds a term built by @p factory for this model's particles (before the first step): a
    /// model rebuilt for other particles (a process's part after migration) builds it again.
    /// Collective; its results enter rhs, Jacobian, products and energy.
    virtual void add_term(const TermFactory& factory) = 0;
    /// Adds @p term itself. A term object serves one set of particles: models whose particles
    /// change (distributed ones) refuse it with mesotherm::Error; give a TermFactory instead.
    virtual void add_term(std::unique_ptr<Term> term) = 0;

    /// Makes @p y the state the neighbour lists (and ghosts) serve. Collective.
    virtual void prepare_state(const double* y) = 0;
    /// Energies at (t, y), over every particle. Collective.
    virtual EnergyParts energy_parts(const double* y, double t = 0.0) = 0;
    /// Boundary flows accumulated over the accepted steps, over every particle. Collective.
    virtual EnergyFlows flows() const = 0;
    /// Restarts the flow accounting (and the neighbour lists) at (t, y). Collective.
    virtual void reset_flows(double t, const double* y) = 0;
    /// Continues the accounting of an earlier run (the same totals on every process). Collective.
    virtual void restore_flows(const EnergyFlows& flows) = 0;
    /// Per-particle fields of every particle, id order, on the root. Collective.
    virtual ParticleFields particle_fields(const double* y, double t = 0.0) = 0;
    /// Total forces on every particle (D x N, id order) on the root. Collective.
    virtual Matrix total_forces(const double* y, double t = 0.0) = 0;
    /// Forces and heating power of the particles this process owns (particle_ids() order),
    /// without gathering: for sums over groups (observables) that each process adds up over
    /// what it owns. Collective.
    virtual ParticleLoads local_loads(const double* y, double t = 0.0) = 0;
    /// The same at the state the last step_accepted() accounted the energy flows at (the
    /// accepted state, or for Verlet the evaluated one it stands for): no evaluation of its own
    /// in general, so per-group integrals follow the flows' rule at no cost. Collective; throws
    /// mesotherm::Error before the first accepted step.
    virtual ParticleLoads accepted_loads() = 0;
    /// Replaces @p values (@p count entries) by their sums over the processes, on every
    /// process (one process: unchanged). Collective.
    virtual void sum_over_processes(double* values, int count) const = 0;

    /// Watches @p flag (null: none) inside evaluations, where the model can stop alone
    /// (stops_within_steps()); see Model::set_stop_flag.
    virtual void set_stop_flag(const std::atomic<bool>* flag) = 0;
    /// The next advance runs from @p from to @p to inside one segment of every held schedule
    /// (Simulation stops at their knots, ModelOptions::rate_jumps). At those two times the held
    /// rates are that segment's: a step ending at a knot must not see the rate after it, nor one
    /// starting there the rate before it. Elsewhere the rates are the schedules' own.
    virtual void set_schedule_interval(double from, double to) = 0;
    /// True when this process may abandon a step on its own when a stop is raised: the model
    /// needs no other process to finish an evaluation. False for a distributed model, whose
    /// processes agree on a stop between advances (any_process) instead.
    virtual bool stops_within_steps() const = 0;

    /// True when @p value is true on some process (collective; on one process: @p value).
    virtual bool any_process(bool value) const = 0;
    /// The largest @p value of any process (collective; on one process: @p value).
    virtual int largest_on_any_process(int value) const = 0;
    /// Runs @p body on the root; every process then throws the root's error, if any, so that
    /// all end the same way. Collective.
    virtual void on_root(const std::function<void()>& body) const = 0;
    /// Runs @p body on every process; when it throws on some, all throw the error of the
    /// lowest rank. Collective.
    virtual void agree_on_failure(const std::function<void()>& body) const = 0;

    /// True when ownership has drifted far enough from the positions that a new cut pays
    /// (ghosts or load grown past ModelOptions::rebalance_ghost_growth). Collective.
    virtual bool rebalance_due(const double* /*y*/) { return false; }
    /// Re-cuts the particles by the positions of @p y, moves each to its new owner and returns
    /// this process's part of the same state in the new layout (layout(), particle_ids() and
    /// global numbering change; the integrator must start afresh). Collective.
    virtual Vector rebalance(double /*t*/, const double* y) { return Eigen::Map<const Vector>(y, size()); }
    /// Re-cuts done so far.
    virtual std::int64_t rebalances() const { return 0; }
};

/// The model of @p system for the processes of @p communicator: the serial Model when it is
/// null or holds one process, else a DistributedModel. Collective. Throws mesotherm::Error naming the first invalid input.
std::unique_ptr<ParticleModel> make_particle_model(const System& system, const ModelOptions& options,
                                                   const Communicator* communicator);

}  // namespace mesotherm
