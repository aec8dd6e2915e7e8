// Case files and whole runs: load_case, parse_case and run_case (what `mesotherm run` does).
#include <pybind11/stl.h>

#include <filesystem>
#include <optional>

#include "bindings.hpp"
#include "communicator.hpp"
#include "convert.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/case_schema.hpp"
#include "mesotherm/run.hpp"

namespace mesotherm::python {
namespace {

std::string toml_string(const std::string& text) {
    std::string out = "\"";
    for (char c : text) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

std::string toml_value(py::handle value, const std::string& key) {
    if (py::isinstance<py::bool_>(value)) return py::cast<bool>(value) ? "true" : "false";
    if (py::isinstance<py::int_>(value)) return py::str(value);
    if (py::isinstance<py::float_>(value)) {
        const double v = py::cast<double>(value);
        if (std::isnan(v)) return "nan";
        if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
        std::string text = py::repr(value);
        return text;
    }
    if (py::isinstance<py::str>(value)) return toml_string(py::cast<std::string>(value));
    if (py::isinstance<py::dict>(value)) {
        std::string text = "{";
        bool first = true;
        for (auto item : py::reinterpret_borrow<py::dict>(value)) {
            text += (first ? "" : ", ") + std::string(py::str(item.first)) + " = " + toml_value(item.second, key);
            first = false;
        }
        return text + "}";
    }
    if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value) || py::isinstance<py::array>(value)) {
        std::string text = "[";
        bool first = true;
        for (auto item : py::reinterpret_borrow<py::iterable>(value)) {
            text += (first ? "" : ", ") + toml_value(item, key);
            first = false;
        }
        return text + "]";
    }
    if (py::hasattr(value, "__index__")) return py::str(py::module_::import("operator").attr("index")(value));
    if (py::hasattr(value, "__float__")) {  // numpy scalars and the like
        const py::object as_float = py::module_::import("builtins").attr("float")(value);
        return toml_value(as_float, key);
    }
    throw py::type_error("overrides: " + key + ": cannot write a " +
                         std::string(py::str(py::type::handle_of(value).attr("__name__"))) + " as a case-file value");
}

// {"run.t_end": 2.0} or ["run.t_end=2.0"] as `section.key=value` strings.
std::vector<std::string> override_strings(py::handle overrides) {
    std::vector<std::string> out;
    if (overrides.is_none()) return out;
    if (py::isinstance<py::dict>(overrides)) {
        for (auto item : py::reinterpret_borrow<py::dict>(overrides)) {
            if (!py::isinstance<py::str>(item.first)) throw py::type_error("overrides: keys must be strings like 'run.t_end'");
            const std::string key = py::str(item.first);
            out.push_back(key + "=" + toml_value(item.second, key));
        }
        return out;
    }
    if (py::isinstance<py::str>(overrides))
        throw py::type_error("overrides: expected a dict {'section.key': value} or a list of 'section.key=value' strings");
    for (auto item : py::reinterpret_borrow<py::iterable>(overrides)) {
        if (!py::isinstance<py::str>(item))
            throw py::type_error("overrides: list entries must be 'section.key=value' strings");
        out.push_back(py::cast<std::string>(item));
    }
    return out;
}

void create_parent_directory(const std::string& path) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (parent.empty()) return;
    std::error_code error;
    std::filesystem::create_directories(parent, error);
    if (error) throw Error(path + ": cannot create directory " + parent.string() + ": " + error.message());
}

RunResult run_case(const py::object& case_or_path, const py::object& overrides, const py::object& output, py::object progress,
                   const py::object& comm) {
    const std::unique_ptr<Communicator> communicator = communicator_argument(comm, "run_case");
    std::vector<std::string> settings = override_strings(overrides);
    if (!output.is_none()) settings.push_back("run.output=" + toml_string(path_argument(output, "run_case: output")));
    Case c;
    if (py::isinstance<Case>(case_or_path)) {
        // A Case is run as it stands (attribute changes included); overrides belong to load_case.
        if (!override_strings(overrides).empty())
            throw py::value_error("run_case: overrides apply to a case file path; for a Case, pass them to "
                                  "load_case or change its attributes");
        c = py::cast<const Case&>(case_or_path);
        if (!output.is_none()) c.run.output = path_argument(output, "run_case: output");
    } else {
        c = load_case(path_argument(case_or_path, "run_case: case"), settings);
    }
    if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
        throw py::type_error("run_case: progress must be callable (it receives a mesotherm.RunProgress)");
    Simulation simulation(build_system(c), c.model, c.integrator, 0.0, communicator.get());
    if (!(c.run.t_end > simulation.time()))
        throw Error(c.name + ": run.t_end = " + std::to_string(c.run.t_end) + " must lie after the start time");
    if (simulation.is_root()) {  // the one process that writes files
        create_parent_directory(c.run.output);
        create_parent_directory(c.run.checkpoint_path());
    }

    // At each progress point: run the callback and look for Ctrl-C; either failing stops the
    // run cleanly (checkpoint written) and the Python exception is raised afterwards.
    std::atomic<bool> stop{false};
    std::optional<py::error_already_set> pending;
    RunHooks hooks;
    hooks.stop_requested = &stop;
    hooks.on_progress = [&](const RunProgress& p) {
        py::gil_scoped_acquire gil;
        if (pending) return;
        try {
            if (PyErr_CheckSignals() != 0) throw py::error_already_set();
            if (!progress.is_none()) progress(p);
        } catch (py::error_already_set& e) {
            pending.emplace(std::move(e));
            stop.store(true);
        }
    };
    RunResult result;
    {
        py::gil_scoped_release release;
        result = run_simulation(simulation, c.run, c.run_text, hooks);
    }
    if (pending) throw *pending;
    return result;
}

void bind_run_types(py::module_& m) {
    py::class_<RunProgress>(m, "RunProgress", "What a run_case progress callback receives.")
        .def_readonly("start_time", &RunProgress::start_time, "Time the run started at.")
        .def_readonly("time", &RunProgress::time, "Current time.")
        .def_readonly("t_end", &RunProgress::t_end, "Time the run ends at.")
        .def_readonly("steps", &RunProgress::steps, "Internal steps so far.")
        .def_readonly("frames", &RunProgress::frames, "Frames written so far.")
        .def_readonly("wall_seconds", &RunProgress::wall_seconds, "Wall time since the run started.")
        .def_readonly("frame_written", &RunProgress::frame_written, "True when this report follows a new frame.")
        .def_readonly("energy", &RunProgress::energy, "EnergyParts (only filled when frame_written).")
        .def("__repr__", [](const RunProgress& p) {
            return "<mesotherm.RunProgress: t = " + std::to_string(p.time) + " / " + std::to_string(p.t_end) + ", " +
                   std::to_string(p.frames) + " frames>";
        });
    py::class_<RunResult>(m, "RunResult", "How a run ended.")
        .def_readonly("interrupted", &RunResult::interrupted, "True when it was stopped early.")
        .def_readonly("time", &RunResult::time, "Time reached.")
        .def_readonly("frames", &RunResult::frames, "Frames written to the output file.")
        .def_readonly("total_steps", &RunResult::total_steps, "H5MD step number of the last state.")
        .def_readonly("stats", &RunResult::stats, "IntegratorStats at the end.")
        .def_readonly("initial_energy", &RunResult::initial_energy, "EnergyParts at the start.")
        .def_readonly("final_energy", &RunResult::final_energy, "EnergyParts at the end.")
        .def_readonly("flows", &RunResult::flows, "EnergyFlows accumulated up to the end.")
        .def_readonly("output", &RunResult::output, "H5MD file written.")
        .def_readonly("checkpoint", &RunResult::checkpoint, "Checkpoint file written.")
        .def("__repr__", [](const RunResult& r) {
            return "<mesotherm.RunResult: t = " + std::to_string(r.time) + ", " + std::to_string(r.frames) +
                   " frames in " + r.output + ">";
        });
}

}  // namespace

void bind_case(py::module_& m) {
    bind_run_types(m);
    py::class_<CaseOptionInfo>(m, "CaseOption", "One case-file option as the case schema declares it (docs/case-files.md).")
        .def_readonly("section", &CaseOptionInfo::section, "Its section: 'potential', ...; 'group' for [[group]] keys.")
        .def_readonly("key", &CaseOptionInfo::key, "The key inside the section.")
        .def_readonly("type", &CaseOptionInfo::type, "Its type, as the docs name it ('number', ...).")
        .def_readonly("default", &CaseOptionInfo::default_text, "Its default, as the docs' table shows it.")
        .def_readonly("range", &CaseOptionInfo::range_text, "Its allowed values as the docs show them ('' for any).")
        .def_readonly("doc", &CaseOptionInfo::doc, "What it means, one line.")
        .def("__repr__", [](const CaseOptionInfo& o) { return "<mesotherm.CaseOption " + o.section + "." + o.key + ">"; });
    m.def("case_options", &case_options,
          "Every option a case file takes (a list of CaseOption), sections in reading order: the schema the "
          "option classes' docstrings are generated from.");
    py::class_<Case>(m, "Case", R"(A case file read and validated: the system spec, model, integrator and run options.

model, integrator and run are live references (``case.run.t_end = 5`` changes this Case, which
Simulation(case) then uses); run_text is the case as read with every option resolved (overrides
applied, defaults written out) and is what run_case() records and reruns when given overrides.)")
        .def_readonly("name", &Case::name, "The file path (used in messages).")
        .def_readonly("source_text", &Case::source_text, "The TOML text exactly as read.")
        .def_readonly("overrides", &Case::overrides, "The 'section.key=value' overrides applied.")
        .def_readonly("run_text", &Case::run_text, "The case as run (every option resolved, overrides applied, paths absolute) as TOML.")
        .def_readwrite("model", &Case::model, "The ModelOptions ([potential], [dissipation], [heat], group conditions).")
        .def_readwrite("integrator", &Case::integrator, "The IntegratorOptions ([integrator]).")
        .def_readwrite("run", &Case::run, "The RunOptions ([run]).")
        .def("system", [](const Case& c) { return build_system(c); }, "The initial System (a new one each call).")
        .def("annotated_text", &Case::annotated_text, "The TOML text with the overrides appended as comments.")
        .def("__repr__", [](const Case& c) { return "<mesotherm.Case " + c.name + ">"; });

    m.def(
        "load_case",
        [](const py::object& path, const py::object& overrides) {
            return load_case(path_argument(path, "load_case: path"), override_strings(overrides));
        },
        py::arg("path"), py::arg("overrides") = py::none(),
        "Read and validate case file `path`, with overrides as {'section.key': value} (or a list of "
        "'section.key=value' strings, as `--set`). mesotherm.Error names the file, the key and the problem.");
    m.def(
        "parse_case",
        [](const std::string& text, const std::string& name, const py::object& overrides) {
            return parse_case(text, name, override_strings(overrides));
        },
        py::arg("text"), py::arg("name") = "<string>", py::arg("overrides") = py::none(),
        "As load_case, from TOML text; name stands for the file in messages.");
    m.def("run_case", &run_case, py::arg("case"), py::arg("overrides") = py::none(), py::arg("output") = py::none(),
          py::arg("progress") = py::none(), py::kw_only(), py::arg("comm") = py::none(),
          R"(Run a case as `mesotherm run` does: integrate to run.t_end writing H5MD frames, observables and
checkpoints. `case` is a path (with overrides as for load_case) or a Case (run as it stands,
its attribute changes included; the output records the case text as read); output replaces run.output;
progress(p) is called with a RunProgress at every progress point (run.progress_reports_per_frame
per frame). Returns a RunResult. Ctrl-C, or an exception raised by progress, stops the run at
the next progress point: the frames so far and a checkpoint are written, then the exception
(KeyboardInterrupt) is raised. mesotherm.Error if the case is invalid or the solver fails.

comm (an mpi4py communicator, e.g. MPI.COMM_WORLD) runs the case on its processes, each of
which calls run_case alike: rank 0 writes the one output file and checkpoint (the serial
run's data, to the solver tolerance), progress is called on every process, and a stop
(Ctrl-C, an exception from progress) on any process stops all of them at the same progress
point. Without mpi4py, comm= is an ImportError.)");
}

}  // namespace mesotherm::python
