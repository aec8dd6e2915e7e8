#pragma once
// What the Python Model and Simulation objects hold.
//
// A Python Simulation is a mesotherm::Simulation, on this process alone or on the processes
// of an mpi4py communicator (comm=). Its step check (run after every accepted internal step,
// from C++, not from inside SUNDIALS) lets Python look for Ctrl-C between steps; on many
// processes they agree at every step whether any of them saw one (ParticleModel::any_process),
// so they all stop after the same step.
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>

#include "mesotherm/model.hpp"
#include "mesotherm/parallel/communicator.hpp"
#include "mesotherm/simulation.hpp"

namespace mesotherm::python {

namespace py = pybind11;

/// Raises mesotherm.Error when @p busy is set: the object is advancing in another thread.
void require_idle(const std::atomic<bool>& busy, const char* what);

/// A Model, owned (mesotherm.Model(system, options)) or borrowed from a Simulation.
struct ModelHandle {
    std::unique_ptr<Model> owned;           ///< set for a free-standing model
    Model* model = nullptr;                 ///< the model used
    const std::atomic<bool>* busy = nullptr;///< the owning simulation's flag, if any

    Model& get() const {
        if (busy) require_idle(*busy, "Model");
        return *model;
    }
};

/// The step check of a Python Simulation: after each accepted step it looks (at most every
/// 50 ms, holding the GIL briefly) whether Python has a pending signal such as Ctrl-C, and if
/// so throws py::error_already_set out of the integrator's advance. On several processes
/// they combine their findings after every step (one collective any_process of the model),
/// so all of them throw after the same step; a process that saw no signal itself raises
/// KeyboardInterrupt.
class SignalWatch {
public:
    explicit SignalWatch(Simulation& simulation) : simulation_(simulation) {}

    /// Looks for signals during the next advances iff @p on. Distributed: @p on must be the
    /// same on every process; only the main thread sees signals, the others just agree.
    void watch(bool on) {
        watching_ = on;
        last_look_ = std::chrono::steady_clock::now();
    }
    /// Time of the last accepted step.
    double last_accepted_time() const { return last_accepted_; }
    void set_last_accepted_time(double t) { last_accepted_ = t; }
    /// The integrator's step check.
    void after_step(double t);

private:
    [[noreturn]] void throw_seen();

    Simulation& simulation_;
    bool watching_ = false;
    double last_accepted_ = 0.0;
    std::chrono::steady_clock::time_point last_look_{};
    std::optional<py::error_already_set> seen_;  ///< a signal's exception, seen here
};

/// The state behind a Python Simulation.
struct SimulationHandle {
    /// On the processes of @p communicator (null: this process alone); @p comm is the mpi4py
    /// object it came from (kept, as Simulation.comm).
    SimulationHandle(const System& system, const ModelOptions& model_options, const IntegratorOptions& options,
                     double t0, std::unique_ptr<Communicator> communicator, py::object comm);
    SimulationHandle(const SimulationHandle&) = delete;
    SimulationHandle& operator=(const SimulationHandle&) = delete;

    /// Integrates to @p t with the GIL released; Ctrl-C stops it after the current step
    /// (time() is then that step's end) and raises KeyboardInterrupt.
    void advance_to(double t);
    /// One internal step with the GIL released.
    void step();
    /// Replaces this process's part of the state and restarts the integrator (as Simulation::restart).
    void restart(double t, const double* y, const EnergyFlows& flows);

    /// The simulation, refusing while it advances in another thread.
    Simulation& get() {
        require_idle(busy, "Simulation");
        return *simulation;
    }
    const Simulation& get() const {
        require_idle(busy, "Simulation");
        return *simulation;
    }

    py::object comm;                             ///< the mpi4py communicator given, or None
    std::unique_ptr<Communicator> communicator;  ///< its handle (null: serial)
    std::unique_ptr<Simulation> simulation;
    SignalWatch signals{*simulation};
    std::atomic<bool> busy{false};
};

}  // namespace mesotherm::python
