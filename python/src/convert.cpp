#include "convert.hpp"

#include <cmath>
#include <sstream>

namespace mesotherm::python {

namespace {

std::string shape_text(const py::array& a) {
    std::string text = "(";
    for (py::ssize_t k = 0; k < a.ndim(); ++k) {
        if (k > 0) text += ", ";
        text += std::to_string(a.shape(k));
    }
    if (a.ndim() == 1) text += ",";
    return text + ")";
}

}  // namespace

py::array_t<double, py::array::c_style | py::array::forcecast> as_float_array(py::handle object,
                                                                              const std::string& what) {
    if (object.is_none()) throw py::type_error(what + ": expected an array of numbers, got None");
    if (py::isinstance<py::str>(object) || py::isinstance<py::bytes>(object))
        throw py::type_error(what + ": expected an array of numbers, got a string");
    auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
    if (!array) {
        PyErr_Clear();
        throw py::type_error(what + ": expected an array of numbers, got " +
                             std::string(py::str(py::type::handle_of(object).attr("__name__"))));
    }
    return array;
}

void require_finite(const double* values, std::int64_t n, const std::string& what) {
    for (std::int64_t i = 0; i < n; ++i) {
        if (std::isfinite(values[i])) continue;
        std::ostringstream text;
        text << what << ": entry " << i << " is not finite (" << values[i] << ")";
        throw py::value_error(text.str());
    }
}

double finite_number(double value, const std::string& what) {
    if (!std::isfinite(value)) {
        std::ostringstream text;
        text << what << ": must be a finite number, got " << value;
        throw py::value_error(text.str());
    }
    return value;
}

Vector to_vector(py::handle object, std::int64_t n, const std::string& what) {
    auto array = as_float_array(object, what);
    if (array.ndim() != 1 || array.shape(0) != n)
        throw py::value_error(what + ": expected shape (" + std::to_string(n) + ",), got " + shape_text(array));
    require_finite(array.data(), n, what);
    return Eigen::Map<const Vector>(array.data(), n);
}

Matrix to_particle_matrix(py::handle object, int dim, std::int64_t particles, const std::string& what) {
    auto array = as_float_array(object, what);
    const std::string expected =
        "(" + (particles < 0 ? std::string("N") : std::to_string(particles)) + ", " + std::to_string(dim) + ")";
    if (array.ndim() != 2 || array.shape(1) != dim || (particles >= 0 && array.shape(0) != particles))
        throw py::value_error(what + ": expected shape " + expected + " (one row per particle), got " +
                              shape_text(array));
    const std::int64_t n = array.shape(0);
    require_finite(array.data(), n * dim, what);
    return Eigen::Map<const Matrix>(array.data(), dim, n);
}

Vec3 to_point(py::handle object, int dim, const std::string& what, bool allow_infinite, double fill) {
    auto array = as_float_array(object, what);
    if (array.ndim() != 1 || array.shape(0) != dim)
        throw py::value_error(what + ": expected " + std::to_string(dim) + " numbers, got shape " +
                              shape_text(array));
    Vec3 point = Vec3::Constant(fill);
    for (int k = 0; k < dim; ++k) {
        const double value = array.data()[k];
        if (std::isnan(value) || (!allow_infinite && std::isinf(value))) {
            std::ostringstream text;
            text << what << ": entry " << k << " is not " << (allow_infinite ? "a number" : "finite") << " ("
                 << value << ")";
            throw py::value_error(text.str());
        }
        point[k] = value;
    }
    return point;
}

py::array_t<double> copy_particles(const Matrix& m) {
    py::array_t<double> array({static_cast<py::ssize_t>(m.cols()), static_cast<py::ssize_t>(m.rows())});
    std::copy(m.data(), m.data() + m.size(), array.mutable_data());
    return array;
}

py::array_t<double> copy_vector(const double* values, std::int64_t n) {
    py::array_t<double> array(static_cast<py::ssize_t>(n));
    std::copy(values, values + n, array.mutable_data());
    return array;
}

py::array_t<double> view_particles(double* data, int dim, std::int64_t particles, py::handle owner) {
    const auto d = static_cast<py::ssize_t>(dim);
    py::array_t<double> array({static_cast<py::ssize_t>(particles), d},
                              {d * static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
                              data, owner);
    return array;
}

py::array_t<double> view_vector(double* data, std::int64_t n, py::handle owner) {
    py::array_t<double> array({static_cast<py::ssize_t>(n)}, {static_cast<py::ssize_t>(sizeof(double))}, data, owner);
    return array;
}

py::tuple point_tuple(const Vec3& v, int dim) {
    py::tuple t(dim);
    for (int k = 0; k < dim; ++k) t[k] = py::float_(v[k]);
    return t;
}

std::string type_name(py::handle object) {
    return py::str(py::type::handle_of(object).attr("__name__"));
}

std::string path_argument(py::handle path, const std::string& what) {
    const py::object fspath = py::module_::import("os").attr("fspath");
    py::object text;
    try {
        text = fspath(path);
    } catch (py::error_already_set&) {
        throw py::type_error(what + ": expected a path (str or os.PathLike), got " +
                             std::string(py::str(py::type::handle_of(path).attr("__name__"))));
    }
    if (!py::isinstance<py::str>(text)) throw py::type_error(what + ": expected a path given as text, got bytes");
    return py::cast<std::string>(text);
}

std::vector<std::string> property_names(py::handle type) {
    std::vector<std::string> names;
    const py::module_ builtins = py::module_::import("builtins");
    const py::object property_type = builtins.attr("property");
    // vars() of a class is a mappingproxy, in definition order.
    for (auto key : builtins.attr("vars")(type)) {
        const std::string name = py::str(key);
        if (name.empty() || name[0] == '_') continue;
        if (py::isinstance(builtins.attr("getattr")(type, key), property_type)) names.push_back(name);
    }
    return names;
}

void apply_keywords(py::handle target, const py::kwargs& keywords, const std::string& type_name) {
    const py::handle type = py::type::handle_of(target);
    const std::vector<std::string> known = property_names(type);
    for (auto item : keywords) {
        const std::string name = py::str(item.first);
        if (std::find(known.begin(), known.end(), name) == known.end()) {
            std::string list;
            for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
            throw py::type_error(type_name + "() got an unexpected keyword argument '" + name + "' (known: " + list +
                                 ")");
        }
        target.attr(item.first) = item.second;
    }
}

std::string repr_from_properties(py::handle object, const std::string& type_name) {
    std::string text = type_name + "(";
    bool first = true;
    for (const std::string& name : property_names(py::type::handle_of(object))) {
        text += (first ? "" : ", ") + name + "=" + std::string(py::repr(object.attr(name.c_str())));
        first = false;
    }
    return text + ")";
}

}  // namespace mesotherm::python
