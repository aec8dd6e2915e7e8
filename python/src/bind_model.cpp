// StateLayout, the energy structs and Model: f(t, y), its Jacobian and the energy, for use
// with any integrator (scipy's solve_ivp included). Every state argument is checked for
// shape and finiteness; results are new arrays.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "handles.hpp"
#include "names.hpp"
#include "mesotherm/sparse.hpp"

namespace mesotherm::python {

void require_idle(const std::atomic<bool>& busy, const char* what) {
    if (busy.load()) throw Error(std::string(what) + ": the simulation is advancing in another thread; wait for it");
}

namespace {

Vector state_argument(const Model& model, const py::object& y, const char* what) {
    return to_vector(y, model.layout().size(), what);
}

double time_argument(double t, const char* what) { return finite_number(t, what); }

py::object csr_matrix(const CsrMatrix& jac) {
    const py::object sparse = py::module_::import("scipy.sparse");
    py::array_t<double> values(static_cast<py::ssize_t>(jac.values.size()));
    std::copy(jac.values.begin(), jac.values.end(), values.mutable_data());
    py::array_t<std::int64_t> columns(static_cast<py::ssize_t>(jac.col_index.size()));
    std::copy(jac.col_index.begin(), jac.col_index.end(), columns.mutable_data());
    py::array_t<std::int64_t> rows(static_cast<py::ssize_t>(jac.row_start.size()));
    std::copy(jac.row_start.begin(), jac.row_start.end(), rows.mutable_data());
    return sparse.attr("csr_matrix")(py::make_tuple(values, columns, rows), py::arg("shape") = py::make_tuple(jac.rows, jac.cols));
}

// Views of the three blocks of a float64 state array (no copy when it already is one).
py::tuple split_state(const StateLayout& layout, const py::object& y) {
    auto array = as_float_array(y, "StateLayout.split: y");
    if (array.ndim() != 1 || array.shape(0) != layout.size())
        throw py::value_error("StateLayout.split: y must have shape (" + std::to_string(layout.size()) + ",)");
    double* data = array.mutable_data();
    return py::make_tuple(view_particles(data + layout.offset(Block::Position), layout.dim, layout.particles, array),
                          view_particles(data + layout.offset(Block::Velocity), layout.dim, layout.particles, array),
                          view_vector(data + layout.offset(Block::Temperature), layout.particles, array));
}

py::slice block_slice(const StateLayout& layout, Block b) {
    return py::slice(static_cast<py::ssize_t>(layout.offset(b)), static_cast<py::ssize_t>(layout.offset(b) + layout.block_size(b)), 1);
}

void bind_layout(py::module_& m) {
    py::class_<StateLayout>(m, "StateLayout",
                            "Where positions, velocities and temperatures sit in the flat ODE state "
                            "y = [x (N*D), v (N*D), T (N)]; x and v are particle-major (x0, y0, x1, y1, ...).")
        .def_readonly("dim", &StateLayout::dim, "The dimension D.")
        .def_readonly("particles", &StateLayout::particles, "The number of particles N.")
        .def_property_readonly("size", &StateLayout::size, "Length of y: (2 D + 1) N.")
        .def_property_readonly("positions", [](const StateLayout& l) { return block_slice(l, Block::Position); },
                               "Slice of y holding the positions.")
        .def_property_readonly("velocities", [](const StateLayout& l) { return block_slice(l, Block::Velocity); },
                               "Slice of y holding the velocities.")
        .def_property_readonly("temperatures", [](const StateLayout& l) { return block_slice(l, Block::Temperature); },
                               "Slice of y holding the temperatures.")
        .def("split", &split_state, py::arg("y"),
             "(x, v, T) of state y: views of shapes (N, D), (N, D), (N,) into y when y is a float64 array "
             "(writing into them changes y), else of a converted copy.")
        .def("__repr__", [](const StateLayout& l) {
            return "mesotherm.StateLayout(dim=" + std::to_string(l.dim) + ", particles=" + std::to_string(l.particles) + ")";
        });
}

void bind_energy(py::module_& m) {
    py::class_<EnergyParts>(m, "EnergyParts", "Kinetic, potential and thermal energy at one state.")
        .def_readonly("kinetic", &EnergyParts::kinetic, "sum m |v|^2 / 2")
        .def_readonly("potential", &EnergyParts::potential, "The conservative energy E(x, T).")
        .def_readonly("thermal", &EnergyParts::thermal, "sum c T")
        .def_readonly("dissipation_rate", &EnergyParts::dissipation_rate, "D (the mechanical power lost is 2 D).")
        .def_property_readonly("total", &EnergyParts::total, "H = kinetic + potential + thermal.")
        .def("__repr__", [](const EnergyParts& e) {
            return "mesotherm.EnergyParts(kinetic=" + std::to_string(e.kinetic) + ", potential=" +
                   std::to_string(e.potential) + ", thermal=" + std::to_string(e.thermal) + ", total=" +
                   std::to_string(e.total()) + ")";
        });
    py::class_<EnergyFlows>(m, "EnergyFlows", "Energy that crossed the boundaries (and was dissipated) since the start.")
        .def(py::init([](double dissipated, double reservoir_heat, double prescribed_work, double external_work,
                         double closure_defect) {
                 EnergyFlows f;
                 f.dissipated = finite_number(dissipated, "EnergyFlows.dissipated");
                 f.reservoir_heat = finite_number(reservoir_heat, "EnergyFlows.reservoir_heat");
                 f.prescribed_work = finite_number(prescribed_work, "EnergyFlows.prescribed_work");
                 f.external_work = finite_number(external_work, "EnergyFlows.external_work");
                 f.closure_defect = finite_number(closure_defect, "EnergyFlows.closure_defect");
                 return f;
             }),
             py::arg("dissipated") = 0.0, py::arg("reservoir_heat") = 0.0, py::arg("prescribed_work") = 0.0,
             py::arg("external_work") = 0.0, py::arg("closure_defect") = 0.0)
        .def_readonly("dissipated", &EnergyFlows::dissipated, "Integral of 2 D: mechanical energy turned into heat.")
        .def_readonly("reservoir_heat", &EnergyFlows::reservoir_heat, "Heat put in by held-temperature groups.")
        .def_readonly("prescribed_work", &EnergyFlows::prescribed_work, "Work done by the holders of held-velocity groups.")
        .def_readonly("external_work", &EnergyFlows::external_work, "Work of external forces on free particles.")
        .def_readonly("closure_defect", &EnergyFlows::closure_defect, "Energy created by the paper closure.")
        .def_property_readonly("supplied", &EnergyFlows::supplied, "reservoir heat + prescribed work + external work.")
        .def("__repr__", [](const EnergyFlows& f) {
            return "mesotherm.EnergyFlows(dissipated=" + std::to_string(f.dissipated) + ", reservoir_heat=" +
                   std::to_string(f.reservoir_heat) + ", prescribed_work=" + std::to_string(f.prescribed_work) +
                   ", external_work=" + std::to_string(f.external_work) + ", closure_defect=" +
                   std::to_string(f.closure_defect) + ")";
        });
}

}  // namespace

void bind_model(py::module_& m) {
    bind_layout(m);
    bind_energy(m);
    py::class_<ModelHandle>(m, "Model", R"(The coupled thermo-mechanical model as an ODE y' = f(t, y), y = [x, v, T].

Model(system, options) builds it from a copy of a System and a ModelOptions; Simulation.model
is the one a simulation integrates. Every method takes the time t (a float) and a state y
(a length-`layout.size` array, e.g. initial_state()) and returns new arrays. `part` selects
the IMEX part of f: 'full' (default), 'explicit' or 'implicit'.

With scipy: ``solve_ivp(model.rhs, (0, t), model.initial_state(), method="BDF",
jac=model.jacobian)``. An external integrator has no accepted-step hook, so every call first
refreshes the neighbour list for y when a particle moved more than half the skin (C++ hosts do
this in step_accepted; see Model.prepare_state in docs/library.md).)")
        .def(py::init([](const System& system, const ModelOptions& options) {
                 ModelHandle h;
                 h.owned = std::make_unique<Model>(system, options);
                 h.model = h.owned.get();
                 return h;
             }),
             py::arg("system"), py::arg("options") = ModelOptions{},
             "Builds the model; mesotherm.Error names an invalid option or a condition on a missing group.")
        .def_property_readonly("layout", [](const ModelHandle& h) { return h.get().layout(); },
                               "The StateLayout of y.")
        .def_property_readonly("size", [](const ModelHandle& h) { return h.get().size(); }, "Length of y.")
        .def_property_readonly("system", [](const ModelHandle& h) { return h.get().system(); },
                               "The System the model was built from (a copy).")
        .def_property_readonly("options", [](const ModelHandle& h) { return h.get().options(); },
                               "The ModelOptions the model was built with (a copy).")
        .def("initial_state", [](const ModelHandle& h) {
                 const Vector y = h.get().initial_state();
                 return copy_vector(y.data(), y.size());
             },
             "The starting state y0 (a new array) built from the system, held velocities and temperatures applied.")
        .def(
            "rhs",
            [](const ModelHandle& h, double t, const py::object& y, const std::string& part) {
                Model& model = h.get();
                const Vector state = state_argument(model, y, "Model.rhs: y");
                model.prepare_state(state.data());  // the list follows any state Python hands in
                py::array_t<double> ydot(static_cast<py::ssize_t>(state.size()));
                model.rhs(time_argument(t, "Model.rhs: t"), state.data(), ydot.mutable_data(), parse_rhs_part(part));
                return ydot;
            },
            py::arg("t"), py::arg("y"), py::arg("part") = "full", "f_part(t, y) as a new array.")
        .def(
            "jacobian",
            [](const ModelHandle& h, double t, const py::object& y, const std::string& part) {
                Model& model = h.get();
                const Vector state = state_argument(model, y, "Model.jacobian: y");
                model.prepare_state(state.data());  // the list follows any state Python hands in
                CsrMatrix jac;
                model.jacobian(time_argument(t, "Model.jacobian: t"), state.data(), parse_rhs_part(part), jac);
                return csr_matrix(jac);
            },
            py::arg("t"), py::arg("y"), py::arg("part") = "full",
            "The exact Jacobian d f_part / dy at (t, y) as a scipy.sparse.csr_matrix (a new matrix).")
        .def(
            "jacobian_times_vector",
            [](const ModelHandle& h, double t, const py::object& y, const py::object& v, const std::string& part) {
                Model& model = h.get();
                const Vector state = state_argument(model, y, "Model.jacobian_times_vector: y");
                model.prepare_state(state.data());  // the list follows any state Python hands in
                const Vector direction = state_argument(model, v, "Model.jacobian_times_vector: v");
                py::array_t<double> jv(static_cast<py::ssize_t>(state.size()));
                model.jacobian_times_vector(time_argument(t, "Model.jacobian_times_vector: t"), state.data(),
                                            direction.data(), jv.mutable_data(), parse_rhs_part(part));
                return jv;
            },
            py::arg("t"), py::arg("y"), py::arg("v"), py::arg("part") = "full",
            "J v, the Jacobian at (t, y) times v, without forming J (a new array).")
        .def(
            "energy",
            [](const ModelHandle& h, double t, const py::object& y) {
                Model& model = h.get();
                const Vector state = state_argument(model, y, "Model.energy: y");
                model.prepare_state(state.data());  // the list follows any state Python hands in
                return model.energy(time_argument(t, "Model.energy: t"), state.data());
            },
            py::arg("t"), py::arg("y"), "Total energy H(y) = kinetic + potential + thermal.")
        .def(
            "energy_parts",
            [](const ModelHandle& h, const py::object& y) {
                Model& model = h.get();
                const Vector state = state_argument(model, y, "Model.energy_parts: y");
                model.prepare_state(state.data());  // the list follows any state Python hands in
                return model.energy_parts(state.data());
            },
            py::arg("y"), "Kinetic, potential and thermal energy and the dissipation rate at y (EnergyParts).")
        .def(
            "total_forces",
            [](const ModelHandle& h, const py::object& y) {
                Model& model = h.get();
                const Vector state = state_argument(model, y, "Model.total_forces: y");
                model.prepare_state(state.data());  // the list follows any state Python hands in
                return copy_particles(model.total_forces(state.data()));
            },
            py::arg("y"), "Force on every particle at y (conservative + dissipative + external), (N, D).")
        .def(
            "step_accepted",
            [](const ModelHandle& h, double t, const py::object& y) {
                Model& model = h.get();
                const Vector state = state_argument(model, y, "Model.step_accepted: y");
                model.prepare_state(state.data());  // the list follows any state Python hands in
                model.step_accepted(time_argument(t, "Model.step_accepted: t"), state.data());
            },
            py::arg("t"), py::arg("y"),
            "Tell the model a step of your integrator ended at (t, y): accumulates the boundary flows.")
        .def(
            "reset_flows",
            [](const ModelHandle& h, double t, const py::object& y) {
                Model& model = h.get();
                const Vector state = state_argument(model, y, "Model.reset_flows: y");
                model.prepare_state(state.data());  // the list follows any state Python hands in
                model.reset_flows(time_argument(t, "Model.reset_flows: t"), state.data());
            },
            py::arg("t"), py::arg("y"), "Restart the flow accounting at (t, y).")
        .def_property_readonly("flows", [](const ModelHandle& h) { return h.get().flows(); },
                               "Boundary flows accumulated over the accepted steps (EnergyFlows, a copy).")
        .def_property_readonly("pattern_version", [](const ModelHandle& h) { return h.get().pattern_version(); },
                               "Increments when the Jacobian's sparsity pattern changes (neighbour rebuild).")
        .def_property_readonly("neighbor_rebuilds", [](const ModelHandle& h) { return h.get().neighbor_rebuilds(); },
                               "Neighbour-list rebuilds so far.")
        .def("__repr__", [](const ModelHandle& h) {
            const StateLayout l = h.get().layout();
            return "<mesotherm.Model: " + std::to_string(l.particles) + " particles in " + std::to_string(l.dim) +
                   "D, " + std::to_string(l.size()) + " unknowns>";
        });
}

}  // namespace mesotherm::python
