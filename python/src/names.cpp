#include "names.hpp"

#include <pybind11/pybind11.h>

namespace mesotherm::python {

namespace py = pybind11;

Boundary parse_boundary(const std::string& name) {
    if (name == "free") return Boundary::Free;
    if (name == "periodic") return Boundary::Periodic;
    throw py::value_error("boundary: unknown kind '" + name + "' (expected 'free' or 'periodic')");
}

std::string to_string(Boundary boundary) { return boundary == Boundary::Periodic ? "periodic" : "free"; }

std::string to_string(PairForm form) { return form == PairForm::Ostermeyer ? "ostermeyer" : "lj"; }

std::string to_string(ManyBodyExponents exponents) {
    return exponents == ManyBodyExponents::Paper ? "paper" : "calibrated";
}

std::string to_string(MixingMode mode) {
    switch (mode) {
    case MixingMode::Constant: return "constant";
    case MixingMode::Linear: return "linear";
    case MixingMode::FirstOrder: return "first-order";
    }
    return "constant";
}

RhsPart parse_rhs_part(const std::string& name) {
    if (name == "full") return RhsPart::Full;
    if (name == "explicit") return RhsPart::Explicit;
    if (name == "implicit") return RhsPart::Implicit;
    throw py::value_error("part: unknown part '" + name + "' (expected 'full', 'explicit' or 'implicit')");
}

}  // namespace mesotherm::python
