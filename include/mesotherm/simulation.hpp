#pragma once
/// @file simulation.hpp
/// @brief The one object a host needs: a System, its physics and an integrator, advanced in time.
///
/// @code
/// mesotherm::System system = mesotherm::System::from_lattice(spec);
/// mesotherm::Simulation sim(system, model_options, integrator_options);
/// sim.advance_to(10.0);
/// std::cout << sim.energy().total() << "\n";
/// @endcode

#include <memory>
#include <vector>

#include "mesotherm/integrator.hpp"
#include "mesotherm/model.hpp"
#include "mesotherm/particle_model.hpp"

namespace mesotherm {

class Communicator;

/// A running simulation. Owns its model and integrator (and through it its SUNDIALS context):
/// two Simulations in one process, on one thread or two, never share state.
///
/// It runs on the processes of a communicator (none, or one of one process: this process
/// alone). Every process constructs it with the same whole system and calls every method below
/// in the same order (they are collective). state(), positions(), velocities() and
/// temperatures() are this process's part (particle_ids() says which particles; on one
/// process, all of them in id order); gathered_state(), gathered_fields() and
/// gathered_forces() give the whole, in particle-id order, on the root (rank 0).
///
/// On several processes the particles migrate as they move: when the model says a new cut
/// pays (ParticleModel::rebalance_due), advance_to() re-cuts at the time it reached and
/// starts the integrator afresh from the same state (stats() keep counting across).
class Simulation {
public:
    /// Builds the model from @p system and @p model, and an integrator starting at @p t0, on
    /// the processes of @p communicator (null: this process alone).
    /// Throws mesotherm::Error naming the first invalid input.
    Simulation(const System& system, const ModelOptions& model, const IntegratorOptions& integrator, double t0 = 0.0,
               const Communicator* communicator = nullptr);
    ~Simulation();
    /// Takes over the model and integrator of @p other (left empty: only destroy or assign it).
    Simulation(Simulation&&) noexcept;
    /// Takes over the model and integrator of the right-hand side, releasing this one's.
    Simulation& operator=(Simulation&&) noexcept;

    /// Integrates to time @p t (exact value there). Throws mesotherm::Error on solver failure.
    void advance_to(double t);
    /// One internal step of the integrator.
    void step();

    /// Current time.
    double time() const;
    /// Current state y = [x, v, T] (layout() tells the blocks): this process's part when distributed.
    const double* state() const;
    /// Where x, v and T sit in state().
    StateLayout layout() const;
    /// Positions, velocities (D x N) and temperatures (N) of the current state.
    Matrix positions() const;
    Matrix velocities() const;     ///< D x N velocities of the current state
    Vector temperatures() const;   ///< N temperatures of the current state

    /// Kinetic, potential and thermal energy now.
    EnergyParts energy();
    /// Energy that crossed the boundaries (and was dissipated) since the start (summed over processes).
    EnergyFlows flows() const;
    /// Solver work counters and timings.
    IntegratorStats stats() const;

    /// Replaces the state (e.g. from a checkpoint) and restarts the integrator at @p t.
    /// @p y is in the layout of state() (this process's part when distributed);
    /// @p flows continues the energy accounting of an earlier run (its totals, on every process).
    void restart(double t, const double* y, const EnergyFlows& flows = {});

    /// The communicator the state is spread over, or null for a simulation on one process.
    const Communicator* communicator() const;
    /// Processes the state is spread over (1: this process alone).
    int processes() const;
    /// True on the process that writes files and prints: rank 0, or the only process.
    bool is_root() const;
    /// The whole system the simulation was built from (box, masses, groups; initial state).
    const System& system() const;
    /// Particle ids (columns of system()) of the particles in state(), in order.
    std::vector<int> particle_ids() const;
    /// The whole state [x, v, T] of state @p y (default: state()), particle-id order, on the
    /// root (empty elsewhere). Collective.
    Vector gathered_state(const double* y = nullptr) const;
    /// The per-particle output fields now, every particle, on the root (empty elsewhere). Collective.
    ParticleFields gathered_fields();
    /// The total forces now (D x N), on the root (empty elsewhere). Collective.
    Matrix gathered_forces();

    /// The physics (owned), on one process or many; add a host's terms here (add_term).
    ParticleModel& model();
    /// The physics (owned).
    const ParticleModel& model() const;
    /// The problem the integrator advances (the model).
    OdeProblem& problem();
    /// The time integrator (owned). Replaced when particles migrate: do not keep the reference
    /// across advance_to(); set stop flags and step checks through the Simulation.
    Integrator& integrator();
    /// Watches @p flag (null: none): once raised, advance_to() and step() end with
    /// StopRequested, within the step under way where the model can stop alone, else at the
    /// next step. Kept across migrations.
    void set_stop_flag(const std::atomic<bool>* flag);
    /// Called after every accepted internal step (see Integrator::set_step_check); kept across migrations.
    void set_step_check(StepCheck check);
    /// Re-cuts so far (particles migrated between processes); 0 on one process.
    std::int64_t rebalances() const;
    const IntegratorOptions& integrator_options() const; ///< the options the integrator was built with

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace mesotherm
