#pragma once
// The comm= argument of Simulation and run_case: an mpi4py communicator as the library's
// Communicator. mpi4py is optional: it is imported (through its C API) only when comm= is
// given, and its absence is then an ImportError saying what to install.
#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "mesotherm/parallel/communicator.hpp"

namespace mesotherm::python {

namespace py = pybind11;

/// The Communicator of the mpi4py communicator @p comm (an mpi4py.MPI.Comm), or null for None
/// (this process alone). ImportError when mpi4py does not import (or the module was built
/// without its header), TypeError naming @p what for another object, ValueError for
/// MPI.COMM_NULL. The caller keeps @p comm alive while the Communicator is used.
std::unique_ptr<Communicator> communicator_argument(py::handle comm, const std::string& what);

}  // namespace mesotherm::python
