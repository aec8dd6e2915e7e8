#pragma once
// Conversions between numpy arrays and mesotherm's Eigen arrays, with the argument checks
// every binding shares: a wrong shape, dtype or a non-finite value is a ValueError or
// TypeError naming the argument, never a crash.
//
// Particle arrays are (N, D) in Python: row i is particle i. That is exactly the memory of
// mesotherm's column-major D x N matrices, so views need no copy.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "mesotherm/types.hpp"

namespace mesotherm::python {

namespace py = pybind11;

/// A float64, C-contiguous array from @p object (converted when needed); TypeError otherwise.
py::array_t<double, py::array::c_style | py::array::forcecast> as_float_array(py::handle object,
                                                                              const std::string& what);

/// Raises ValueError naming @p what and the entry when one of @p n values is NaN or infinite.
void require_finite(const double* values, std::int64_t n, const std::string& what);

/// A finite number from @p value; ValueError naming @p what otherwise.
double finite_number(double value, const std::string& what);

/// Copies @p object, which must be a length-@p n vector of finite numbers, into a Vector.
Vector to_vector(py::handle object, std::int64_t n, const std::string& what);

/// Copies @p object, shape (N, dim) (N = @p particles, or any N when @p particles < 0), of
/// finite numbers, into a D x N Matrix.
Matrix to_particle_matrix(py::handle object, int dim, std::int64_t particles, const std::string& what);

/// A point of @p dim (2 or 3) finite numbers (or +-inf when @p allow_infinite) as a Vec3,
/// unused entries set to @p fill.
Vec3 to_point(py::handle object, int dim, const std::string& what, bool allow_infinite = false, double fill = 0.0);

/// A new (N, D) array holding a copy of the D x N matrix @p m.
py::array_t<double> copy_particles(const Matrix& m);
/// A new 1-D array holding a copy of @p values.
py::array_t<double> copy_vector(const double* values, std::int64_t n);
/// An (N, D) array viewing the D x N column-major data at @p data, kept alive by @p owner.
py::array_t<double> view_particles(double* data, int dim, std::int64_t particles, py::handle owner);
/// A 1-D array viewing @p n values at @p data, kept alive by @p owner.
py::array_t<double> view_vector(double* data, std::int64_t n, py::handle owner);

/// The first @p dim entries of @p v as a tuple.
py::tuple point_tuple(const Vec3& v, int dim);

/// Applies keyword arguments to a freshly built options object @p target (a Python wrapper of
/// a C++ struct) through its properties; an unknown name is a TypeError listing the known ones.
void apply_keywords(py::handle target, const py::kwargs& keywords, const std::string& type_name);

/// The file system path @p path (a str or os.PathLike); TypeError naming @p what otherwise.
std::string path_argument(py::handle path, const std::string& what);

/// The name of @p object's type, for messages.
std::string type_name(py::handle object);

/// py::cast<T>(@p object), or a TypeError "<what>: expected <expected>, got <type>".
template <class T>
T cast_argument(py::handle object, const std::string& what, const std::string& expected) {
    try {
        return py::cast<T>(object);
    } catch (py::cast_error&) {
        throw py::type_error(what + ": expected " + expected + ", got " + type_name(object));
    }
}

/// The names of the properties of @p type (for messages and repr).
std::vector<std::string> property_names(py::handle type);

/// "Name(a=1, b='x')" built from the properties of @p object.
std::string repr_from_properties(py::handle object, const std::string& type_name);

}  // namespace mesotherm::python
