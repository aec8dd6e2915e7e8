#pragma once
// Case-file names of the library's enums, both ways; an unknown name is a ValueError that
// lists the valid ones. Python takes and shows these strings where C++ uses enums.
#include <string>

#include "mesotherm/box.hpp"
#include "mesotherm/ode_problem.hpp"
#include "mesotherm/physics/potential_params.hpp"

namespace mesotherm::python {

Boundary parse_boundary(const std::string& name);
std::string to_string(Boundary boundary);
std::string to_string(PairForm form);
std::string to_string(ManyBodyExponents exponents);
std::string to_string(MixingMode mode);
/// "full", "explicit" or "implicit".
RhsPart parse_rhs_part(const std::string& name);

}  // namespace mesotherm::python
