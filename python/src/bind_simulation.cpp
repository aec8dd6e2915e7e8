// IntegratorStats and Simulation: advancing with the GIL released, Ctrl-C between steps,
// copies of the state out, restarts with a modified state in.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "handles.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/h5md_writer.hpp"

namespace mesotherm::python {

void InterruptibleProblem::step_accepted(double t, const double* y) {
    model_.step_accepted(t, y);
    last_accepted_ = t;
    if (!watching_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_check_ < std::chrono::milliseconds(50)) return;
    last_check_ = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

SimulationHandle::SimulationHandle(const System& system, const ModelOptions& model_options,
                                   const IntegratorOptions& integrator_options, double t0)
    : model_(std::make_unique<Model>(system, model_options)),
      problem_(std::make_unique<InterruptibleProblem>(*model_)),
      options(integrator_options) {
    const Vector y0 = model_->initial_state();
    model_->reset_flows(t0, y0.data());
    integrator_ = Integrator::create(*problem_, options, t0, y0.data());
    problem_->set_last_accepted_time(t0);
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
    if (t < integrator_->time())
        throw py::value_error("Simulation.advance_to: t = " + std::to_string(t) + " is before the current time " +
                              std::to_string(integrator_->time()));
    problem_->watch_signals(on_main_thread());
    try {
        py::gil_scoped_release release;
        integrator_->advance_to(t);
    } catch (py::error_already_set&) {
        // Stopped by a signal right after an accepted step: settle time() on that step's end
        // (no further step is taken), then let the KeyboardInterrupt propagate.
        problem_->watch_signals(false);
        const double reached = problem_->last_accepted_time();
        {
            py::gil_scoped_release release;
            integrator_->advance_to(reached);
        }
        throw;
    }
    problem_->watch_signals(false);
}

void SimulationHandle::step() {
    BusyGuard guard(busy);
    problem_->watch_signals(false);
    py::gil_scoped_release release;
    integrator_->step();
}

void SimulationHandle::restart(double t, const double* y, const EnergyFlows& flows) {
    BusyGuard guard(busy);
    model_->reset_flows(t, y);
    model_->restore_flows(flows);
    integrator_->reset(t, y);
    problem_->set_last_accepted_time(t);
}

namespace {

Vector current_state(const SimulationHandle& s) {
    const Integrator& integrator = s.integrator();
    return Eigen::Map<const Vector>(integrator.state(), s.model_->layout().size());
}

// Replaces one block of the current state and restarts the integrator from it.
void replace_block(SimulationHandle& s, Block block, const Vector& values) {
    Vector y = current_state(s);
    const StateLayout layout = s.model_->layout();
    y.segment(layout.offset(block), layout.block_size(block)) = values;
    s.restart(s.integrator().time(), y.data(), s.model_->flows());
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
    const Model& model = s.model();
    const StateLayout layout = model.layout();
    const Vector y = current_state(s);
    H5mdWriterOptions options;
    options.author = author;
    H5mdWriter writer(path, model.system().box(), model.system().masses(), options);
    writer.append_frame(s.integrator().stats().steps, s.integrator().time(), layout.positions(y.data()),
                        layout.velocities(y.data()), layout.temperatures(y.data()));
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
the next step starts from the new values.)")
        .def(py::init([](const System& system, const std::optional<ModelOptions>& model,
                         const std::optional<IntegratorOptions>& integrator, double t0) {
                 finite_number(t0, "Simulation: t0");
                 return std::make_unique<SimulationHandle>(system, model.value_or(ModelOptions{}),
                                                           integrator.value_or(IntegratorOptions{}), t0);
             }),
             py::arg("system"), py::arg("model") = py::none(), py::arg("integrator") = py::none(), py::arg("t0") = 0.0,
             "Simulation(system, model=ModelOptions(), integrator=IntegratorOptions(), t0=0.0); mesotherm.Error "
             "names the first invalid input.")
        .def(py::init([](const Case& c) {
                 return std::make_unique<SimulationHandle>(build_system(c), c.model, c.integrator, 0.0);
             }),
             py::arg("case"), "Simulation(case): the simulation a case file describes (its initial System, model and "
                              "integrator), at t = 0.")
        .def("advance_to", &SimulationHandle::advance_to, py::arg("t"),
             "Integrate to time t (>= time; exactly t with stop_at_output). mesotherm.Error if the solver fails "
             "(time is then its last successful step); KeyboardInterrupt on Ctrl-C (see the class help).")
        .def("step", &SimulationHandle::step, "Take one internal step of the integrator.")
        .def_property_readonly("time", [](const SimulationHandle& s) { return s.integrator().time(); }, "Current time.")
        .def_property_readonly("layout", [](const SimulationHandle& s) { return s.model_->layout(); },
                               "Where x, v and T sit in state.")
        .def_property_readonly("state", [](const SimulationHandle& s) {
            const Vector y = current_state(s);
            return copy_vector(y.data(), y.size());
        }, "The current state y = [x, v, T] (a copy).")
        .def_property(
            "positions", [](const SimulationHandle& s) { return copy_particles(s.model_->layout().positions(current_state(s).data())); },
            [](SimulationHandle& s, const py::object& value) {
                const StateLayout l = s.model_->layout();
                const Matrix x = to_particle_matrix(value, l.dim, l.particles, "Simulation.positions");
                replace_block(s, Block::Position, Eigen::Map<const Vector>(x.data(), x.size()));
            },
            "Positions (N, D) now: a copy. Assigning restarts from the new positions.")
        .def_property(
            "velocities", [](const SimulationHandle& s) { return copy_particles(s.model_->layout().velocities(current_state(s).data())); },
            [](SimulationHandle& s, const py::object& value) {
                const StateLayout l = s.model_->layout();
                const Matrix v = to_particle_matrix(value, l.dim, l.particles, "Simulation.velocities");
                replace_block(s, Block::Velocity, Eigen::Map<const Vector>(v.data(), v.size()));
            },
            "Velocities (N, D) now: a copy. Assigning restarts from the new velocities.")
        .def_property(
            "temperatures", [](const SimulationHandle& s) {
                const Vector y = current_state(s);
                const StateLayout l = s.model_->layout();
                return copy_vector(y.data() + l.offset(Block::Temperature), l.particles);
            },
            [](SimulationHandle& s, const py::object& value) {
                const Vector T = to_vector(value, s.model_->layout().particles, "Simulation.temperatures");
                if (T.minCoeff() < 0) throw py::value_error("Simulation.temperatures: must be >= 0");
                replace_block(s, Block::Temperature, T);
            },
            "Temperatures (N,) now: a copy. Assigning (values >= 0) restarts from the new temperatures.")
        .def("energy", [](SimulationHandle& s) {
            const Vector y = current_state(s);
            return s.model().energy_parts(y.data());
        }, "Kinetic, potential and thermal energy now (EnergyParts).")
        .def("flows", [](SimulationHandle& s) { return s.model().flows(); },
             "Energy that crossed the boundaries (and was dissipated) since the start (EnergyFlows).")
        .def("stats", [](const SimulationHandle& s) { return s.integrator().stats(); },
             "Solver work counters and timings (IntegratorStats).")
        .def(
            "restart",
            [](SimulationHandle& s, double t, const py::object& y, const std::optional<EnergyFlows>& flows) {
                finite_number(t, "Simulation.restart: t");
                const Vector state = to_vector(y, s.model_->layout().size(), "Simulation.restart: y");
                s.restart(t, state.data(), flows.value_or(EnergyFlows{}));
            },
            py::arg("t"), py::arg("y"), py::arg("flows") = py::none(),
            "Replace the state by y at time t and restart the integrator; flows continues an earlier run's "
            "energy accounting (default: from zero).")
        .def_property_readonly("model", [](py::object self) {
            auto& s = py::cast<SimulationHandle&>(self);
            ModelHandle h;
            h.model = s.model_.get();
            h.busy = &s.busy;
            py::object handle = py::cast(std::move(h));
            py::detail::keep_alive_impl(handle, self);
            return handle;
        }, "The Model being integrated (shares the simulation's neighbour list and energy accounting).")
        .def_property_readonly("integrator_options", [](const SimulationHandle& s) { return s.options; },
                               "The IntegratorOptions it was built with (a copy).")
        .def_property_readonly("description", [](const SimulationHandle& s) { return s.integrator().description(); },
                               "The back end, e.g. 'cvode-bdf + klu'.")
        .def("write_h5md", &write_snapshot, py::arg("path"), py::arg("author") = "unknown",
             "Write the current state as a one-frame H5MD file (with its XDMF sidecar), readable by "
             "mesotherm.H5mdReader, `mesotherm info`, h5py and ParaView; mesotherm.Error on I/O failure.")
        .def("__repr__", [](const SimulationHandle& s) {
            return "<mesotherm.Simulation: " + std::to_string(s.model_->layout().particles) + " particles, t = " +
                   std::to_string(s.integrator().time()) + ", " + s.integrator().description() + ">";
        });
}

}  // namespace mesotherm::python
