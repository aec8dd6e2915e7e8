#pragma once
// The parts of the `mesotherm` Python module, one per area of the public API; module.cpp
// calls them in dependency order.
#include <pybind11/pybind11.h>

#include <string>
#include <utility>

#include "mesotherm/error.hpp"

namespace mesotherm::python {

namespace py = pybind11;

void bind_system(py::module_& m);      // Box, System, lattices, groups
void bind_options(py::module_& m);     // Potential, Dissipation, Heat, GroupCondition, ModelOptions, IntegratorOptions, RunOptions
void bind_model(py::module_& m);       // StateLayout, EnergyParts, EnergyFlows, Model
void bind_case(py::module_& m);        // Case, load_case, parse_case, run_case
void bind_simulation(py::module_& m);  // IntegratorStats, Simulation
void bind_h5md(py::module_& m);        // H5mdReader, H5mdWriter, read_state

/// Runs @p body, turning a mesotherm::Error (a rejected argument) into a ValueError.
template <class Body>
decltype(auto) value_error_on_failure(Body&& body) {
    try {
        return std::forward<Body>(body)();
    } catch (const Error& error) {
        throw py::value_error(error.what());
    }
}

}  // namespace mesotherm::python
