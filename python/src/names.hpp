#pragma once
// The library's enums as Python strings. The names are the library's tables (the enums' headers,
// include/mesotherm/enum_names.hpp): to_string gives them, and the parse functions below turn a
// name back, an unknown one being a ValueError that lists the known ones.
#include <string>

#include "mesotherm/box.hpp"
#include "mesotherm/ode_problem.hpp"
#include "mesotherm/physics/potential_params.hpp"

namespace mesotherm::python {

/// mesotherm::parse_boundary, raising ValueError.
Boundary parse_boundary(const std::string& name);
/// mesotherm::parse_rhs_part ("full", "explicit" or "implicit"), raising ValueError.
RhsPart parse_rhs_part(const std::string& name);

}  // namespace mesotherm::python
