#include "names.hpp"

#include "bindings.hpp"

namespace mesotherm::python {

Boundary parse_boundary(const std::string& name) {
    return value_error_on_failure([&] { return mesotherm::parse_boundary(name); });
}

RhsPart parse_rhs_part(const std::string& name) {
    return value_error_on_failure([&] { return mesotherm::parse_rhs_part(name); });
}

}  // namespace mesotherm::python
