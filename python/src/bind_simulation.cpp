// IntegratorStats and Simulation: advancing with the GIL released, Ctrl-C between steps,
// copies of the state out, restarts with a modified state in.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "communicator.hpp"
#include "convert.hpp"
#include "handles.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/h5md_writer.hpp"

namespace mesotherm::python {

void SignalWatch::after_step(double t) {
    last_accepted_ = t;
    if (!watching_) return;
    if (!seen_) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_look_ >= std::chrono::milliseconds(50)) {
            last_look_ = now;
            py::gil_scoped_acquire gil;
            if (PyErr_CheckSignals() != 0) seen_.emplace();
        }
    }
    if (simulation_.processes() == 1) {
        if (seen_) throw_seen();
        return;
    }
    if (!simulation_.model().any_process(seen_.has_value())) return;
    if (seen_) throw_seen();
    py::gil_scoped_acquire gil;
    PyErr_SetNone(PyExc_KeyboardInterrupt);  // another process saw the signal
    throw py::error_already_set();
}

void SignalWatch::throw_seen() {
    py::error_already_set error = std::move(*seen_);
    seen_.reset();
    throw error;
}

SimulationHandle::SimulationHandle(const System& system, const ModelOptions& model_options,
                                   const IntegratorOptions& integrator_options, double t0,
                                   std::unique_ptr<Communicator> communicator_, py::object comm_)
    : comm(std::move(comm_)),
      communicator(std::move(communicator_)),
      simulation(std::make_unique<Simulation>(system, model_options, integrator_options, t0, communicator.get())) {
    simulation->set_step_check([this](double t, const double*) { signals.after_step(t); });
    signals.set_last_accepted_time(t0);
}

namespace {

/// Marks a simulation busy for the lifetime of the guard; mesotherm.Error if it already is.
class BusyGuard {
public:
    explicit BusyGuard(std::atomic<bool>& busy) : busy_(busy) {
        if (busy_.exchange(true)) throw Error("Simulation: already advancing in another thread");
    }
    ~BusyGuard() { busy_.store(false); }
    BusyGuard(const BusyGuard&) = delete;
    BusyGuard& operator=(const BusyGuard&) = delete;

private:
    std::atomic<bool>& busy_;
};

bool on_main_thread() {
    const py::module_ threading = py::module_::import("threading");
    const py::object main_ident = threading.attr("main_thread")().attr("ident");
    return main_ident.equal(threading.attr("get_ident")());
}

}  // namespace

void SimulationHandle::advance_to(double t) {
    finite_number(t, "Simulation.advance_to: t");
    BusyGuard guard(busy);
    if (t < simulation->time())
        throw py::value_error("Simulation.advance_to: t = " + std::to_string(t) + " is before the current time " +
                              std::to_string(simulation->time()));
    // Only the main thread sees signals; where processes agree on a stop, every one takes part.
    signals.watch(!simulation->model().stops_within_steps() || on_main_thread());
    try {
        py::gil_scoped_release release;
        simulation->advance_to(t);
    } catch (py::error_already_set&) {
        // Stopped by a signal right after an accepted step: settle time() on that step's end
        // (no further step is taken), then let the KeyboardInterrupt propagate.
        signals.watch(false);
        const double reached = signals.last_accepted_time();
        {
            py::gil_scoped_release release;
            simulation->advance_to(reached);
        }
        throw;
    }
    signals.watch(false);
}

void SimulationHandle::step() {
    BusyGuard guard(busy);
    signals.watch(false);
    py::gil_scoped_release release;
    simulation->step();
}

void SimulationHandle::restart(double t, const double* y, const EnergyFlows& flows) {
    BusyGuard guard(busy);
    simulation->restart(t, y, flows);
    signals.set_last_accepted_time(t);
}

namespace {

// The layout of the whole state (every particle), which Python shows.
StateLayout whole_layout(const SimulationHandle& s) {
    const System& system = s.get().system();
    return StateLayout{system.dim(), system.size()};
}

// The whole current state on the root, in particle-id order (collective); None elsewhere.
std::optional<Vector> gathered_state(const SimulationHandle& s) {
    Vector y = s.get().gathered_state();
    if (!s.get().is_root()) return std::nullopt;
    return y;
}

// This process's part of the whole state @p whole (every process holds all of it).
Vector local_part(const SimulationHandle& s, const Vector& whole) { return s.get().model().local_part(whole.data()); }

// Replaces one block of the current state by @p values (the whole block, given on every
// process) and restarts the integrator from it.
void replace_block(SimulationHandle& s, Block block, const Vector& values) {
    const Simulation& sim = s.get();
    const StateLayout all = whole_layout(s);
    Vector whole = Vector::Zero(all.size());
    whole.segment(all.offset(block), all.block_size(block)) = values;
    const Vector mine = local_part(s, whole);
    const StateLayout layout = sim.layout();
    Vector y = Eigen::Map<const Vector>(sim.state(), layout.size());
    y.segment(layout.offset(block), layout.block_size(block)) = mine.segment(layout.offset(block), layout.block_size(block));
    s.restart(sim.time(), y.data(), sim.flows());
}

py::object particles_or_none(const std::optional<Vector>& y, const StateLayout& l, Block block) {
    if (!y) return py::none();
    if (block == Block::Temperature) return copy_vector(y->data() + l.offset(Block::Temperature), l.particles);
    return copy_particles(block == Block::Position ? l.positions(y->data()) : l.velocities(y->data()));
}

py::dict stats_dict(const IntegratorStats& s) {
    py::dict d;
    d["steps"] = s.steps;
    d["failed_steps"] = s.failed_steps;
    d["error_test_failures"] = s.error_test_failures;
    d["convergence_failures"] = s.convergence_failures;
    d["refused_states"] = s.refused_states;
    d["trial_rebuilds"] = s.trial_rebuilds;
    d["rhs_evaluations"] = s.rhs_evaluations;
    d["jacobian_setups"] = s.jacobian_setups;
    d["preconditioner_setups"] = s.preconditioner_setups;
    d["preconditioner_rescales"] = s.preconditioner_rescales;
    d["preconditioner_solves"] = s.preconditioner_solves;
    d["newton_iterations"] = s.newton_iterations;
    d["linear_iterations"] = s.linear_iterations;
    d["jacobian_products"] = s.jacobian_products;
    d["neighbor_rebuilds"] = s.neighbor_rebuilds;
    d["klu_symbolic_analyses"] = s.klu_symbolic_analyses;
    d["rhs_seconds"] = s.rhs_seconds;
    d["jacobian_seconds"] = s.jacobian_seconds;
    d["linear_solve_seconds"] = s.linear_solve_seconds;
    d["jacobian_product_seconds"] = s.jacobian_product_seconds;
    d["preconditioner_solve_seconds"] = s.preconditioner_solve_seconds;
    d["total_seconds"] = s.total_seconds;
    return d;
}

void write_snapshot(SimulationHandle& s, const py::object& path_object, const std::string& author) {
    const std::string path = path_argument(path_object, "Simulation.write_h5md: path");
    const std::optional<Vector> y = gathered_state(s);  // collective
    if (!y) return;                                       // the root writes
    const Simulation& sim = s.get();
    const StateLayout layout = whole_layout(s);
    H5mdWriterOptions options;
    options.author = author;
    H5mdWriter writer(path, sim.system().box(), sim.system().masses(), options);
    writer.append_frame(sim.stats().steps, sim.time(), layout.positions(y->data()), layout.velocities(y->data()),
                        layout.temperatures(y->data()));
    writer.close();
}

void bind_stats(py::module_& m) {
    py::class_<IntegratorStats>(m, "IntegratorStats", "Solver work counters and wall times since the start or the last restart.")
        .def_readonly("steps", &IntegratorStats::steps, "Accepted internal steps.")
        .def_readonly("failed_steps", &IntegratorStats::failed_steps, "Error-test plus convergence failures.")
        .def_readonly("error_test_failures", &IntegratorStats::error_test_failures,
                      "Failed steps whose local error estimate was too large.")
        .def_readonly("convergence_failures", &IntegratorStats::convergence_failures,
                      "Failed steps whose Newton (or fixed-point) iteration did not converge.")
        .def_readonly("refused_states", &IntegratorStats::refused_states,
                      "Trial states refused for moving a particle beyond half the neighbour-list skin.")
        .def_readonly("trial_rebuilds", &IntegratorStats::trial_rebuilds,
                      "Neighbour lists rebuilt at a trial state instead of refusing it.")
        .def_readonly("rhs_evaluations", &IntegratorStats::rhs_evaluations, "Evaluations of f.")
        .def_readonly("jacobian_setups", &IntegratorStats::jacobian_setups, "Jacobian evaluations.")
        .def_readonly("preconditioner_setups", &IntegratorStats::preconditioner_setups,
                      "Preconditioner setups with new Jacobian data.")
        .def_readonly("preconditioner_rescales", &IntegratorStats::preconditioner_rescales,
                      "Setups that only rescaled the last preconditioner to a new gamma (SUNDIALS' jok).")
        .def_readonly("preconditioner_solves", &IntegratorStats::preconditioner_solves, "Preconditioner solves.")
        .def_readonly("newton_iterations", &IntegratorStats::newton_iterations, "Nonlinear iterations.")
        .def_readonly("linear_iterations", &IntegratorStats::linear_iterations, "Krylov iterations.")
        .def_readonly("jacobian_products", &IntegratorStats::jacobian_products, "Jacobian-vector products (GMRES).")
        .def_readonly("neighbor_rebuilds", &IntegratorStats::neighbor_rebuilds, "Neighbour-list rebuilds.")
        .def_readonly("klu_symbolic_analyses", &IntegratorStats::klu_symbolic_analyses, "KLU symbolic factorisations.")
        .def_readonly("rhs_seconds", &IntegratorStats::rhs_seconds, "Wall time in f.")
        .def_readonly("jacobian_seconds", &IntegratorStats::jacobian_seconds, "Wall time in Jacobian setups.")
        .def_readonly("linear_solve_seconds", &IntegratorStats::linear_solve_seconds, "Wall time in linear solves.")
        .def_readonly("jacobian_product_seconds", &IntegratorStats::jacobian_product_seconds,
                      "Wall time in Jacobian-vector products (part of linear_solve_seconds).")
        .def_readonly("preconditioner_solve_seconds", &IntegratorStats::preconditioner_solve_seconds,
                      "Wall time in preconditioner solves (part of linear_solve_seconds).")
        .def_readonly("total_seconds", &IntegratorStats::total_seconds, "Wall time advancing.")
        .def("as_dict", &stats_dict, "Every counter as a dict.")
        .def("__str__", [](const IntegratorStats& s) { return to_string(s); })
        .def("__repr__", [](const IntegratorStats& s) {
            return "<mesotherm.IntegratorStats: " + std::to_string(s.steps) + " steps, " +
                   std::to_string(s.rhs_evaluations) + " rhs evaluations>";
        });
}

}  // namespace

void bind_simulation(py::module_& m) {
    bind_stats(m);
    py::class_<SimulationHandle>(m, "Simulation", R"(A System, its physics and an integrator, advanced in time.

    sim = mesotherm.Simulation(system, mesotherm.ModelOptions(...), mesotherm.IntegratorOptions(...))
    sim = mesotherm.Simulation(mesotherm.load_case("examples/melting-slab.toml"))
    sim.advance_to(10.0)
    sim.temperatures, sim.energy().total, sim.stats().steps

advance_to() and step() release the GIL (other Python threads run meanwhile). Ctrl-C during
advance_to() stops it after the current internal step: time is then that step's end, the
state is valid, and KeyboardInterrupt is raised; advance_to() may be called again.

Arrays: positions, velocities (N, D), temperatures (N,) and state ((2D+1)N,) are *copies* of
the current state (new float64 arrays; changing them changes nothing). Assigning to
positions, velocities or temperatures (same shape) replaces that part of the state and
restarts the integrator there (as restart(): statistics start again, energy flows continue);
the next step starts from the new values.

comm=MPI.COMM_WORLD (an mpi4py communicator; mpi4py is needed only then) runs one simulation
on its processes, each of which builds it alike and calls every method in the same order
(they are collective). It gives the serial answer to the solver tolerance. state, positions,
velocities and temperatures are then the whole state, gathered in particle-id order on rank 0
(is_root), and None on the other processes; an assignment or restart() takes the whole array
on every process. energy() and flows() are the totals on every process; model is not
available. Ctrl-C on any process stops all of them after the same step.)")
        .def(py::init([](const System& system, const std::optional<ModelOptions>& model,
                         const std::optional<IntegratorOptions>& integrator, double t0, const py::object& comm) {
                 finite_number(t0, "Simulation: t0");
                 return std::make_unique<SimulationHandle>(system, model.value_or(ModelOptions{}),
                                                           integrator.value_or(IntegratorOptions{}), t0,
                                                           communicator_argument(comm, "Simulation"), comm);
             }),
             py::arg("system"), py::arg("model") = py::none(), py::arg("integrator") = py::none(), py::arg("t0") = 0.0,
             py::kw_only(), py::arg("comm") = py::none(),
             "Simulation(system, model=ModelOptions(), integrator=IntegratorOptions(), t0=0.0, *, comm=None); "
             "mesotherm.Error names the first invalid input. comm: an mpi4py communicator to run on (see the "
             "class help).")
        .def(py::init([](const Case& c, const py::object& comm) {
                 return std::make_unique<SimulationHandle>(build_system(c), c.model, c.integrator, 0.0,
                                                           communicator_argument(comm, "Simulation"), comm);
             }),
             py::arg("case"), py::kw_only(), py::arg("comm") = py::none(),
             "Simulation(case, *, comm=None): the simulation a case file describes (its initial System, model and "
             "integrator), at t = 0.")
        .def("advance_to", &SimulationHandle::advance_to, py::arg("t"),
             "Integrate to time t (>= time; exactly t with stop_at_output). mesotherm.Error if the solver fails "
             "(time is then its last successful step); KeyboardInterrupt on Ctrl-C (see the class help).")
        .def("step", &SimulationHandle::step, "Take one internal step of the integrator.")
        .def_property_readonly("time", [](const SimulationHandle& s) { return s.get().time(); }, "Current time.")
        .def_property_readonly("layout", &whole_layout, "Where x, v and T sit in state (every particle).")
        .def_property_readonly("state", [](const SimulationHandle& s) -> py::object {
            const std::optional<Vector> y = gathered_state(s);
            if (!y) return py::none();
            return copy_vector(y->data(), y->size());
        }, "The current state y = [x, v, T] (a copy; distributed: on rank 0, None elsewhere).")
        .def_property(
            "positions", [](const SimulationHandle& s) { return particles_or_none(gathered_state(s), whole_layout(s), Block::Position); },
            [](SimulationHandle& s, const py::object& value) {
                const StateLayout l = whole_layout(s);
                const Matrix x = to_particle_matrix(value, l.dim, l.particles, "Simulation.positions");
                replace_block(s, Block::Position, Eigen::Map<const Vector>(x.data(), x.size()));
            },
            "Positions (N, D) now: a copy. Assigning restarts from the new positions.")
        .def_property(
            "velocities", [](const SimulationHandle& s) { return particles_or_none(gathered_state(s), whole_layout(s), Block::Velocity); },
            [](SimulationHandle& s, const py::object& value) {
                const StateLayout l = whole_layout(s);
                const Matrix v = to_particle_matrix(value, l.dim, l.particles, "Simulation.velocities");
                replace_block(s, Block::Velocity, Eigen::Map<const Vector>(v.data(), v.size()));
            },
            "Velocities (N, D) now: a copy. Assigning restarts from the new velocities.")
        .def_property(
            "temperatures", [](const SimulationHandle& s) { return particles_or_none(gathered_state(s), whole_layout(s), Block::Temperature); },
            [](SimulationHandle& s, const py::object& value) {
                const Vector T = to_vector(value, whole_layout(s).particles, "Simulation.temperatures");
                if (T.minCoeff() < 0) throw py::value_error("Simulation.temperatures: must be >= 0");
                replace_block(s, Block::Temperature, T);
            },
            "Temperatures (N,) now: a copy. Assigning (values >= 0) restarts from the new temperatures.")
        .def("energy", [](SimulationHandle& s) { return s.get().energy(); },
             "Kinetic, potential and thermal energy now (EnergyParts).")
        .def("flows", [](SimulationHandle& s) { return s.get().flows(); },
             "Energy that crossed the boundaries (and was dissipated) since the start (EnergyFlows).")
        .def("stats", [](const SimulationHandle& s) { return s.get().stats(); },
             "Solver work counters and timings (IntegratorStats).")
        .def(
            "restart",
            [](SimulationHandle& s, double t, const py::object& y, const std::optional<EnergyFlows>& flows) {
                finite_number(t, "Simulation.restart: t");
                const Vector whole = to_vector(y, whole_layout(s).size(), "Simulation.restart: y");
                const Vector mine = local_part(s, whole);
                s.restart(t, mine.data(), flows.value_or(EnergyFlows{}));
            },
            py::arg("t"), py::arg("y"), py::arg("flows") = py::none(),
            "Replace the state by y (every particle) at time t and restart the integrator; flows continues an "
            "earlier run's energy accounting (default: from zero).")
        .def_property_readonly("model", [](py::object self) {
            auto& s = py::cast<SimulationHandle&>(self);
            auto* model = dynamic_cast<Model*>(&s.get().model());
            if (model == nullptr)
                throw Error("Simulation.model: a simulation on " + std::to_string(s.get().processes()) +
                            " processes has no one Model to show (each process holds its part)");
            ModelHandle h;
            h.model = model;
            h.busy = &s.busy;
            py::object handle = py::cast(std::move(h));
            py::detail::keep_alive_impl(handle, self);
            return handle;
        }, "The Model being integrated (shares the simulation's neighbour list and energy accounting); "
           "mesotherm.Error when distributed.")
        .def_property_readonly("integrator_options", [](const SimulationHandle& s) { return s.get().integrator_options(); },
                               "The IntegratorOptions it was built with (a copy).")
        .def_property_readonly("description", [](SimulationHandle& s) { return s.get().integrator().description(); },
                               "The back end, e.g. 'cvode-bdf + klu'.")
        .def_property_readonly("comm", [](const SimulationHandle& s) { return s.comm; },
                               "The mpi4py communicator it runs on, or None.")
        .def_property_readonly("distributed", [](const SimulationHandle& s) { return s.get().processes() > 1; },
                               "True when the state is spread over several processes.")
        .def_property_readonly("is_root", [](const SimulationHandle& s) { return s.get().is_root(); },
                               "True on the process that holds the gathered state and writes files: rank 0, "
                               "or the only process.")
        .def_property_readonly("particle_ids", [](const SimulationHandle& s) { return s.get().particle_ids(); },
                               "The particles (System indices) this process integrates now, in order: all of "
                               "them on one process; on several they migrate as the particles move.")
        .def("write_h5md", &write_snapshot, py::arg("path"), py::arg("author") = "unknown",
             "Write the current state as a one-frame H5MD file (with its XDMF sidecar), readable by "
             "mesotherm.H5mdReader, `mesotherm info`, h5py and ParaView; mesotherm.Error on I/O failure. "
             "Distributed: collective, rank 0 writes.")
        .def("__repr__", [](SimulationHandle& s) {
            Simulation& sim = s.get();
            std::string text = "<mesotherm.Simulation: " + std::to_string(sim.system().size()) + " particles, t = " +
                               std::to_string(sim.time()) + ", " + sim.integrator().description();
            if (sim.processes() > 1) text += ", " + std::to_string(sim.processes()) + " MPI processes";
            return text + ">";
        });
}

}  // namespace mesotherm::python
