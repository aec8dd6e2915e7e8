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

namespace mesotherm {

class Communicator;
class DistributedModel;

/// A running simulation. Owns its Model and Integrator (and through it its SUNDIALS context):
/// two Simulations in one process, on one thread or two, never share state.
///
/// Given a communicator of P > 1 processes, the simulation is distributed (DistributedModel):
/// every process constructs it with the same whole system and calls every method below in the
/// same order (they are collective). state(), positions(), velocities() and temperatures() are
/// then this process's part (particle_ids() says which particles); gathered_state(),
/// gathered_fields() and gathered_forces() give the whole, in particle-id order, on rank 0.
/// With no communicator, or one of one process, it runs serially as always.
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

    /// True when the state is spread over several processes.
    bool distributed() const;
    /// The communicator when distributed(), else null.
    const Communicator* communicator() const;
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

    /// The physics (owned). Serial simulations only: throws mesotherm::Error when distributed().
    Model& model();
    /// The physics (owned). Serial simulations only: throws mesotherm::Error when distributed().
    const Model& model() const;
    /// The problem the integrator advances (the Model, or the DistributedModel).
    OdeProblem& problem();
    Integrator& integrator();                            ///< the time integrator (owned)
    const IntegratorOptions& integrator_options() const; ///< the options the integrator was built with

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace mesotherm
