// Box, lattices and System. System arrays are exposed as writable (N, D) views of the
// System's own storage.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "names.hpp"
#include "mesotherm/system.hpp"

namespace mesotherm::python {
namespace {

std::array<Boundary, 3> to_boundaries(const py::object& object, int dim, Boundary fill) {
    std::array<Boundary, 3> boundary{fill, fill, fill};
    if (object.is_none()) return boundary;
    if (py::isinstance<py::str>(object)) {
        const Boundary b = parse_boundary(py::cast<std::string>(object));
        for (int k = 0; k < dim; ++k) boundary[k] = b;
        return boundary;
    }
    const auto items = cast_argument<std::vector<std::string>>(object, "boundary", "a string or a sequence of strings");
    if (static_cast<int>(items.size()) != dim)
        throw py::value_error("boundary: expected " + std::to_string(dim) + " entries (one per axis), got " +
                              std::to_string(items.size()));
    for (int k = 0; k < dim; ++k) boundary[k] = parse_boundary(items[k]);
    return boundary;
}

py::tuple boundary_tuple(const Box& box) {
    py::tuple t(box.dim);
    for (int k = 0; k < box.dim; ++k) t[k] = py::str(to_string(box.boundary[k]));
    return t;
}

Box make_box(const py::object& lo, const py::object& hi, const py::object& boundary) {
    const auto lo_array = as_float_array(lo, "Box: lo");
    if (lo_array.ndim() != 1 || (lo_array.shape(0) != 2 && lo_array.shape(0) != 3))
        throw py::value_error("Box: lo must hold 2 or 3 numbers (the dimension)");
    Box box;
    box.dim = static_cast<int>(lo_array.shape(0));
    box.lo = to_point(lo, box.dim, "Box: lo");
    box.hi = to_point(hi, box.dim, "Box: hi", false, 1.0);
    box.boundary = to_boundaries(boundary, box.dim, Boundary::Free);
    value_error_on_failure([&] { box.validate(); });
    return box;
}

py::array_t<int> members_array(const Group& group) {
    py::array_t<int> a(static_cast<py::ssize_t>(group.members.size()));
    std::copy(group.members.begin(), group.members.end(), a.mutable_data());
    return a;
}

System make_system(const py::object& positions, const py::object& velocities, const py::object& temperatures, const py::object& masses,
                   const py::object& box_object) {
    if (box_object.is_none()) throw py::type_error("System(): box is required, e.g. box=mesotherm.Box(lo, hi)");
    const Box box = cast_argument<Box>(box_object, "System: box", "a mesotherm.Box");
    const Matrix x = to_particle_matrix(positions, box.dim, -1, "System: positions");
    System system(box, x);
    const std::int64_t n = x.cols();
    if (!velocities.is_none()) system.velocities() = to_particle_matrix(velocities, box.dim, n, "System: velocities");
    if (!temperatures.is_none()) system.temperatures() = to_vector(temperatures, n, "System: temperatures");
    if (!masses.is_none()) system.masses() = to_vector(masses, n, "System: masses");
    value_error_on_failure([&] { system.validate(); });
    return system;
}

System lattice_system(const std::string& lattice, const py::object& cells, double spacing, const py::object& boundary, double mass,
                      double temperature) {
    LatticeSpec spec;
    value_error_on_failure([&] { spec.kind = parse_lattice_kind(lattice); });
    const int dim = lattice_dimension(spec.kind);
    spec.cells = {dim == 2 ? 10 : 5, dim == 2 ? 10 : 5, dim == 2 ? 1 : 5};
    if (!cells.is_none()) {
        const auto given = cast_argument<std::vector<int>>(cells, "System.from_lattice: cells", "a sequence of integers");
        if (static_cast<int>(given.size()) != dim)
            throw py::value_error("System.from_lattice: cells must hold " + std::to_string(dim) + " integers for '" +
                                  lattice + "', got " + std::to_string(given.size()));
        for (int k = 0; k < dim; ++k) {
            if (given[k] < 1) throw py::value_error("System.from_lattice: cells must each be >= 1");
            spec.cells[k] = given[k];
        }
    }
    if (!(std::isfinite(spacing) && spacing > 0))
        throw py::value_error("System.from_lattice: spacing must be finite and > 0, got " + std::to_string(spacing));
    if (!(std::isfinite(mass) && mass > 0))
        throw py::value_error("System.from_lattice: mass must be finite and > 0, got " + std::to_string(mass));
    if (!(std::isfinite(temperature) && temperature >= 0))
        throw py::value_error("System.from_lattice: temperature must be finite and >= 0, got " +
                              std::to_string(temperature));
    spec.spacing = spacing;
    spec.boundary = to_boundaries(boundary, dim, Boundary::Periodic);
    System system = value_error_on_failure([&] { return System::from_lattice(spec); });
    system.set_uniform_mass(mass);
    system.set_uniform_temperature(temperature);
    return system;
}

}  // namespace

void bind_system(py::module_& m) {
    py::class_<Box>(m, "Box", "An axis-aligned box in 2 or 3 dimensions with a boundary kind per axis.")
        .def(py::init(&make_box), py::arg("lo"), py::arg("hi"), py::arg("boundary") = py::none(),
             "Box(lo, hi, boundary=None): corners lo and hi (2 or 3 numbers: the dimension); boundary is "
             "'free' or 'periodic', one string for every axis or a sequence with one per axis (default: all "
             "free).")
        .def_property_readonly("dim", [](const Box& b) { return b.dim; }, "The dimension D (2 or 3).")
        .def_property_readonly("lo", [](const Box& b) { return point_tuple(b.lo, b.dim); }, "Lower corner.")
        .def_property_readonly("hi", [](const Box& b) { return point_tuple(b.hi, b.dim); }, "Upper corner.")
        .def_property_readonly("boundary", &boundary_tuple, "Boundary kind of each axis ('free' or 'periodic').")
        .def_property_readonly("lengths", [](const Box& b) { return point_tuple(b.hi - b.lo, b.dim); },
                               "Edge lengths hi - lo.")
        .def_property_readonly("volume", &Box::volume, "Volume (area in 2D).")
        .def("__repr__", [](const Box& b) {
            return "mesotherm.Box(lo=" + std::string(py::repr(point_tuple(b.lo, b.dim))) +
                   ", hi=" + std::string(py::repr(point_tuple(b.hi, b.dim))) +
                   ", boundary=" + std::string(py::repr(boundary_tuple(b))) + ")";
        });

    py::class_<System>(m, "System", R"(Particles in a box: positions, velocities, temperatures, masses and named groups.

Arrays are numpy arrays with one row per particle: positions and velocities have shape
(N, D), temperatures and masses shape (N,), all float64. The properties return *views* of
the System's own memory: writing into them (``system.temperatures[:10] = 0.8``) changes the
System. Assigning a whole array (``system.velocities = v``) copies it in (same shape).
A Simulation or Model takes a *copy* of the System when it is built: later changes to the
System do not reach it.)")
        .def(py::init(&make_system), py::arg("positions"), py::arg("velocities") = py::none(),
             py::arg("temperatures") = py::none(), py::arg("masses") = py::none(), py::arg("box") = py::none(),
             "System(positions, velocities=None, temperatures=None, masses=None, box=...): particles at "
             "positions (N, D) in box (a mesotherm.Box of dimension D); velocities default to 0, temperatures "
             "to 0, masses to 1. Raises ValueError on wrong shapes, non-finite values, non-positive masses or "
             "negative temperatures.")
        .def_static("from_lattice", &lattice_system, py::arg("lattice") = "hex", py::arg("cells") = py::none(),
                    py::arg("spacing") = 1.0, py::arg("boundary") = py::none(), py::arg("mass") = 1.0,
                    py::arg("temperature") = 0.0,
                    "A perfect crystal, with the names and defaults of the case file's [system] section: lattice "
                    "'hex' or 'square' (2D), 'fcc' or 'sc' (3D); cells per axis (default 10 per axis in 2D, 5 in "
                    "3D); nearest-neighbour spacing; boundary 'periodic' or 'free' per axis (default all "
                    "periodic); uniform mass and temperature.")
        .def_property_readonly("dim", &System::dim, "The dimension D (2 or 3).")
        .def_property_readonly("size", &System::size, "The number of particles N.")
        .def("__len__", &System::size)
        .def_property_readonly("box", [](const System& s) { return s.box(); }, "The box (a copy).")
        .def_property(
            "positions",
            [](py::object self) {
                auto& s = py::cast<System&>(self);
                return view_particles(s.positions().data(), s.dim(), s.size(), self);
            },
            [](System& s, const py::object& value) {
                s.positions() = to_particle_matrix(value, s.dim(), s.size(), "System.positions");
            },
            "Positions (N, D), unwrapped: a writable view; assigning copies in.")
        .def_property(
            "velocities",
            [](py::object self) {
                auto& s = py::cast<System&>(self);
                return view_particles(s.velocities().data(), s.dim(), s.size(), self);
            },
            [](System& s, const py::object& value) {
                s.velocities() = to_particle_matrix(value, s.dim(), s.size(), "System.velocities");
            },
            "Velocities (N, D): a writable view; assigning copies in.")
        .def_property(
            "temperatures",
            [](py::object self) {
                auto& s = py::cast<System&>(self);
                return view_vector(s.temperatures().data(), s.size(), self);
            },
            [](System& s, const py::object& value) {
                s.temperatures() = to_vector(value, s.size(), "System.temperatures");
            },
            "Temperatures (N,): a writable view; assigning copies in (must stay >= 0).")
        .def_property(
            "masses",
            [](py::object self) {
                auto& s = py::cast<System&>(self);
                return view_vector(s.masses().data(), s.size(), self);
            },
            [](System& s, const py::object& value) { s.masses() = to_vector(value, s.size(), "System.masses"); },
            "Masses (N,): a writable view; assigning copies in (must stay > 0).")
        .def(
            "add_group",
            [](System& s, const std::string& name, const py::object& lo, const py::object& hi, const py::object& members) {
                if (name.empty()) throw py::value_error("System.add_group: the name must not be empty");
                if (!members.is_none()) {
                    if (!lo.is_none() || !hi.is_none())
                        throw py::value_error("System.add_group: give either a region (lo, hi) or members, not both");
                    std::vector<int> indices = cast_argument<std::vector<int>>(members, "System.add_group: members", "a sequence of particle indices");
                    for (int i : indices)
                        if (i < 0 || i >= s.size())
                            throw py::value_error("System.add_group: member " + std::to_string(i) +
                                                  " is not a particle index (0 <= i < " + std::to_string(s.size()) +
                                                  ")");
                    return members_array(s.add_group(name, std::move(indices)));
                }
                Region region;
                if (!lo.is_none()) region.lo = to_point(lo, s.dim(), "System.add_group: lo", true, -1e300);
                if (!hi.is_none()) region.hi = to_point(hi, s.dim(), "System.add_group: hi", true, 1e300);
                for (int k = 0; k < s.dim(); ++k)
                    if (region.lo[k] > region.hi[k])
                        throw py::value_error("System.add_group: lo must not exceed hi on any axis");
                return members_array(s.add_group(name, region));
            },
            py::arg("name"), py::arg("lo") = py::none(), py::arg("hi") = py::none(), py::arg("members") = py::none(),
            "Adds (or replaces) group `name`: the particles with lo <= x <= hi on every axis (lo, hi: D "
            "numbers, -inf/inf allowed, default unbounded, as a case file's [[group]] region), or the "
            "particle indices `members`. Returns the member indices.")
        .def(
            "group", [](const System& s, const std::string& name) { return members_array(s.group(name)); },
            py::arg("name"), "The member indices of group `name`; mesotherm.Error if there is none.")
        .def_property_readonly(
            "groups",
            [](const System& s) {
                py::dict d;
                for (const Group& g : s.groups()) d[py::str(g.name)] = members_array(g);
                return d;
            },
            "Every group as {name: member indices} (copies), in the order added.")
        .def("validate", &System::validate, py::arg("min_distance") = 0.0,
             "Raises mesotherm.Error on inconsistent sizes, non-finite values, non-positive masses, negative "
             "temperatures or two particles closer than min_distance.")
        .def("__repr__", [](const System& s) {
            return "<mesotherm.System: " + std::to_string(s.size()) + " particles in " + std::to_string(s.dim()) +
                   "D, " + std::to_string(s.groups().size()) + " groups>";
        });
}

}  // namespace mesotherm::python
