// The compiled part of the `mesotherm` package (mesotherm/_core); mesotherm/__init__.py
// re-exports it.
#include "bindings.hpp"

#include "mesotherm/version.hpp"

PYBIND11_MODULE(_core, m) {
    namespace py = pybind11;
    using namespace mesotherm::python;
    // Classes report `mesotherm` as their module (help() and repr show mesotherm.System).
    const py::object own_name = m.attr("__name__");
    m.attr("__name__") = "mesotherm";
    m.doc() = "mesotherm: melting and freezing particle systems (compiled core).";

    auto& error = py::register_exception<mesotherm::Error>(m, "Error", PyExc_Exception);
    error.doc() =
        "Every failure the mesotherm library reports (bad case file, invalid physics, solver failure, I/O "
        "error); str() is the library's one-line message.";

    // Any other failed conversion of an argument is a TypeError, not a RuntimeError.
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const py::cast_error& e) {
            PyErr_SetString(PyExc_TypeError, (std::string("mesotherm: wrong argument type: ") + e.what()).c_str());
        }
    });

    m.attr("__version__") = mesotherm::version();
    bind_system(m);
    bind_options(m);
    bind_model(m);
    bind_case(m);
    bind_simulation(m);
    bind_h5md(m);
    m.attr("__name__") = own_name;
}
