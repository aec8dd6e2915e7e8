// H5MD files: reading frames and observables (copies into new arrays), writing frames.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/io/h5md_writer.hpp"

namespace mesotherm::python {
namespace {

py::dict frame_dict(const H5mdFrame& f) {
    py::dict d;
    d["step"] = f.step;
    d["time"] = f.time;
    d["positions"] = copy_particles(f.positions);
    d["velocities"] = copy_particles(f.velocities);
    d["temperatures"] = copy_vector(f.temperatures.data(), f.temperatures.size());
    d["forces"] = f.forces ? py::object(copy_particles(*f.forces)) : py::none();
    return d;
}

py::dict statistics_dict(const SolverStatistics& statistics) {
    py::dict d;
    for (const auto& [name, value] : statistics)
        d[py::str(name)] = std::visit([](auto v) { return py::cast(v); }, value);
    return d;
}

void bind_reader(py::module_& m) {
    py::class_<H5mdReader>(m, "H5mdReader", R"(An H5MD file written by mesotherm (a run's output, a checkpoint, write_h5md).

    with mesotherm.H5mdReader("results/melting-slab.h5") as f:
        frame = f.frame(-1)           # dict: step, time, positions (N, D), velocities, temperatures, forces
        t, total = f.observable("total_energy")[1:]

Every array returned is a new copy. Only completely written frames are seen (a file still
being written shows the frames flushed when it was opened).)")
        .def(py::init([](const py::object& path) {
                 return std::make_unique<H5mdReader>(path_argument(path, "H5mdReader: path"));
             }),
             py::arg("path"), "Open path read-only; mesotherm.Error if it is missing or not a mesotherm H5MD file.")
        .def("__enter__", [](py::object self) { return self; })
        .def("__exit__", [](py::object, py::args) { return false; })
        .def_property_readonly("path", &H5mdReader::path)
        .def_property_readonly("dim", &H5mdReader::dimension, "The dimension D.")
        .def_property_readonly("particles", &H5mdReader::particle_count, "The number of particles N.")
        .def_property_readonly("box", &H5mdReader::box, "The box (a mesotherm.Box).")
        .def_property_readonly("masses", [](const H5mdReader& r) { return copy_vector(r.masses().data(), r.masses().size()); },
                               "Masses (N,).")
        .def_property_readonly("has_forces", &H5mdReader::has_forces, "True when forces are stored.")
        .def_property_readonly("frame_count", &H5mdReader::frame_count, "Number of completely written frames.")
        .def("__len__", &H5mdReader::frame_count)
        .def_property_readonly("times", [](const H5mdReader& r) {
            const std::vector<double> t = r.times();
            return copy_vector(t.data(), static_cast<std::int64_t>(t.size()));
        }, "Time of every frame.")
        .def_property_readonly("steps", &H5mdReader::steps, "Step of every frame.")
        .def(
            "frame",
            [](const H5mdReader& r, std::int64_t index) {
                const std::int64_t n = r.frame_count();
                if (index < -n || index >= n)
                    throw py::index_error("H5mdReader.frame: index " + std::to_string(index) + " out of range for " +
                                          std::to_string(n) + " frames");
                return frame_dict(r.read_frame(index));
            },
            py::arg("index"),
            "Frame `index` (negative counts from the end) as a dict: step, time, positions (N, D), velocities "
            "(N, D), temperatures (N,), forces (N, D) or None.")
        .def_property_readonly("observable_names", &H5mdReader::observable_names, "Names of the stored observables.")
        .def(
            "observable",
            [](const H5mdReader& r, const std::string& name) {
                const H5mdObservable o = r.observable(name);
                py::array_t<std::int64_t> steps(static_cast<py::ssize_t>(o.steps.size()));
                std::copy(o.steps.begin(), o.steps.end(), steps.mutable_data());
                return py::make_tuple(steps, copy_vector(o.times.data(), static_cast<std::int64_t>(o.times.size())),
                                      copy_vector(o.values.data(), static_cast<std::int64_t>(o.values.size())));
            },
            py::arg("name"), "Observable `name` as (steps, times, values) arrays; mesotherm.Error if there is none.")
        .def_property_readonly("case_text", &H5mdReader::case_text, "The case as run ('' when absent).")
        .def_property_readonly("solver_statistics", [](const H5mdReader& r) { return statistics_dict(r.solver_statistics()); },
                               "Solver statistics stored at the end of the run (a dict).");
}

void bind_writer(py::module_& m) {
    py::class_<H5mdWriter>(m, "H5mdWriter", R"(Writes an H5MD file frame by frame (flushed as written), with an XDMF sidecar for ParaView.

    with mesotherm.H5mdWriter("out.h5", sim.model.system.box, sim.model.system.masses) as w:
        for k, t in enumerate(times):
            sim.advance_to(t)
            w.append_frame(k, t, sim.positions, sim.velocities, sim.temperatures))")
        .def(py::init([](const py::object& path, const Box& box, const py::object& masses, const std::string& author, bool xdmf,
                         const std::string& case_text) {
                 const Vector mass = to_vector(masses, py::len(masses), "H5mdWriter: masses");
                 H5mdWriterOptions options;
                 options.author = author;
                 options.write_xdmf = xdmf;
                 options.case_text = case_text;
                 return std::make_unique<H5mdWriter>(
                     path_argument(path, "H5mdWriter: path"), box, mass, options);
             }),
             py::arg("path"), py::arg("box"), py::arg("masses"), py::arg("author") = "unknown", py::arg("xdmf") = true,
             py::arg("case_text") = "", "Create (truncating) path for particles with masses (N,) in box.")
        .def("__enter__", [](py::object self) { return self; })
        .def("__exit__", [](H5mdWriter& w, py::args) {
            w.close();
            return false;
        })
        .def(
            "append_frame",
            [](H5mdWriter& w, std::int64_t step, double time, const py::object& x, const py::object& v, const py::object& T, const py::object& forces) {
                const auto n = static_cast<std::int64_t>(py::len(T));
                const Vector temperatures = to_vector(T, n, "H5mdWriter.append_frame: temperatures");
                const auto dim_of = as_float_array(x, "H5mdWriter.append_frame: positions");
                if (dim_of.ndim() != 2) throw py::value_error("H5mdWriter.append_frame: positions must be (N, D)");
                const int dim = static_cast<int>(dim_of.shape(1));
                const Matrix positions = to_particle_matrix(x, dim, n, "H5mdWriter.append_frame: positions");
                const Matrix velocities = to_particle_matrix(v, dim, n, "H5mdWriter.append_frame: velocities");
                std::optional<Matrix> f;
                if (!forces.is_none()) f = to_particle_matrix(forces, dim, n, "H5mdWriter.append_frame: forces");
                w.append_frame(step, finite_number(time, "H5mdWriter.append_frame: time"), positions, velocities,
                               temperatures, f ? &*f : nullptr);
            },
            py::arg("step"), py::arg("time"), py::arg("positions"), py::arg("velocities"), py::arg("temperatures"),
            py::arg("forces") = py::none(),
            "Append a frame (steps must increase); positions, velocities, forces (N, D), temperatures (N,).")
        .def("append_observables", &H5mdWriter::append_observables, py::arg("step"), py::arg("time"), py::arg("values"),
             "Append one entry to each observable in values ({name: float}).")
        .def("close", &H5mdWriter::close, "Write the final XDMF sidecar and close the file.")
        .def_property_readonly("path", &H5mdWriter::path)
        .def_property_readonly("xdmf_path", &H5mdWriter::xdmf_path)
        .def_property_readonly("frame_count", &H5mdWriter::frame_count);
}

}  // namespace

void bind_h5md(py::module_& m) {
    bind_reader(m);
    bind_writer(m);
}

}  // namespace mesotherm::python
