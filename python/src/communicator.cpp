#include "communicator.hpp"

#include "convert.hpp"

#if MESOTHERM_PYTHON_MPI4PY
#include <mpi4py/mpi4py.h>
#endif

namespace mesotherm::python {
namespace {

constexpr const char* install_hint = "mpi4py (Debian: apt install python3-mpi4py)";

#if MESOTHERM_PYTHON_MPI4PY
// mpi4py's C API, imported on first use (import_mpi4py imports mpi4py.MPI, which initialises
// MPI); ImportError when that fails.
void import_mpi4py_once(const std::string& what) {
    static bool imported = false;
    if (imported) return;
    if (import_mpi4py() < 0) {
        const py::error_already_set cause;
        throw py::import_error(what + ": comm= needs " + install_hint + ", which does not import: " + cause.what());
    }
    imported = true;
}
#endif

}  // namespace

std::unique_ptr<Communicator> communicator_argument(py::handle comm, const std::string& what) {
    if (comm.is_none()) return nullptr;
#if MESOTHERM_PYTHON_MPI4PY
    import_mpi4py_once(what);
    MPI_Comm* handle = PyMPIComm_Get(comm.ptr());
    if (handle == nullptr) {
        PyErr_Clear();
        throw py::type_error(what + ": comm: expected an mpi4py.MPI.Comm, got " + type_name(comm));
    }
    if (*handle == MPI_COMM_NULL) throw py::value_error(what + ": comm is MPI.COMM_NULL");
    return std::make_unique<Communicator>(*handle);
#else
    throw py::import_error(what + ": comm= needs " + std::string(install_hint) +
                           ", whose C header was not found when this module was built");
#endif
}

}  // namespace mesotherm::python
