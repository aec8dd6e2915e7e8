#include "mesotherm/physics/heat_params.hpp"

#include <cmath>

#include "mesotherm/error.hpp"

namespace mesotherm {

void HeatParams::validate() const {
    require(std::isfinite(capacity) && capacity > 0.0, "heat: capacity must be finite and > 0");
    require(std::isfinite(conductivity) && conductivity >= 0.0,
            "heat: conductivity must be finite and >= 0");
    require(std::isfinite(radius) && radius > 1.0,
            "heat: radius must exceed 1 (units of r0): the kernel is normalised at r0");
}

HeatingMode parse_heating_mode(const std::string& name) {
    if (name == "local") return HeatingMode::Local;
    if (name == "paper") return HeatingMode::Paper;
    throw Error("heat: heating must be \"local\" or \"paper\", got \"" + name + "\"");
}

HeatClosure parse_heat_closure(const std::string& name) {
    if (name == "paper") return HeatClosure::Paper;
    if (name == "consistent") return HeatClosure::Consistent;
    throw Error("heat: closure must be \"paper\" or \"consistent\", got \"" + name + "\"");
}

std::string to_string(HeatingMode mode) { return mode == HeatingMode::Paper ? "paper" : "local"; }

std::string to_string(HeatClosure closure) {
    return closure == HeatClosure::Consistent ? "consistent" : "paper";
}

}  // namespace mesotherm
