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

#include "mesotherm/integrator.hpp"
#include "mesotherm/model.hpp"

namespace mesotherm {

/// A running simulation. Owns its Model and Integrator (and through it its SUNDIALS context):
/// two Simulations in one process, on one thread or two, never share state.
class Simulation {
public:
    /// Builds the model from @p system and @p model, and an integrator starting at @p t0.
    /// Throws mesotherm::Error naming the first invalid input.
    Simulation(const System& system, const ModelOptions& model, const IntegratorOptions& integrator, double t0 = 0.0);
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
    /// Current state y = [x, v, T] (layout() tells the blocks).
    const double* state() const;
    /// Where x, v and T sit in state().
    StateLayout layout() const;
    /// Positions, velocities (D x N) and temperatures (N) of the current state.
    Matrix positions() const;
    Matrix velocities() const;     ///< D x N velocities of the current state
    Vector temperatures() const;   ///< N temperatures of the current state

    /// Kinetic, potential and thermal energy now.
    EnergyParts energy();
    /// Energy that crossed the boundaries (and was dissipated) since the start.
    const EnergyFlows& flows() const;
    /// Solver work counters and timings.
    IntegratorStats stats() const;

    /// Replaces the state (e.g. from a checkpoint) and restarts the integrator at @p t.
    /// @p flows continues the energy accounting of an earlier run.
    void restart(double t, const double* y, const EnergyFlows& flows = {});

    Model& model();                                      ///< the physics (owned)
    const Model& model() const;                          ///< the physics (owned)
    Integrator& integrator();                            ///< the time integrator (owned)
    const IntegratorOptions& integrator_options() const; ///< the options the integrator was built with

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace mesotherm
