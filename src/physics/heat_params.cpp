#include "mesotherm/physics/heat_params.hpp"

#include <cmath>

#include "mesotherm/error.hpp"
#include "mesotherm/physics/material.hpp"

namespace mesotherm {

void HeatParams::validate() const {
    require(std::isfinite(capacity) && capacity > 0.0, "heat: capacity must be finite and > 0");
    require(std::isfinite(conductivity) && conductivity >= 0.0,
            "heat: conductivity must be finite and >= 0");
    require(std::isfinite(radius) && radius > 1.0,
            "heat: radius must exceed 1 (units of r0): the kernel is normalised at r0");
}

double HeatParams::bond_conductivity_of(int i, int j) const {
    if (particle_conductivity.empty()) return conductivity;
    return bond_conductivity(particle_conductivity[std::size_t(i)], particle_conductivity[std::size_t(j)]);
}

HeatingMode parse_heating_mode(const std::string& name) { return parse_enum(heating_mode_names, name, "heating mode"); }
HeatClosure parse_heat_closure(const std::string& name) { return parse_enum(heat_closure_names, name, "heat closure"); }
std::string to_string(HeatingMode mode) { return name_of(heating_mode_names, mode); }
std::string to_string(HeatClosure closure) { return name_of(heat_closure_names, closure); }

}  // namespace mesotherm
