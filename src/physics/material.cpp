#include "mesotherm/physics/material.hpp"

#include <cmath>

#include "mesotherm/error.hpp"

namespace mesotherm {

void Material::validate() const {
    const std::string what = "material '" + name + "': ";
    require(std::isfinite(Tm) && Tm > 0.0, what + "Tm must be finite and > 0");
    require(std::isfinite(width) && width > 0.0, what + "width must be finite and > 0");
    require(std::isfinite(eta) && eta >= 0.0, what + "eta must be finite and >= 0");
    require(std::isfinite(zeta) && zeta >= 0.0, what + "zeta must be finite and >= 0");
    require(std::isfinite(capacity) && capacity > 0.0, what + "capacity must be finite and > 0");
    require(std::isfinite(conductivity) && conductivity >= 0.0, what + "conductivity must be finite and >= 0");
}

}  // namespace mesotherm
