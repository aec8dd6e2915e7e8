#include "mesotherm/physics/dissipation_params.hpp"

#include <cmath>

#include "mesotherm/error.hpp"

namespace mesotherm {

void DissipationParams::validate() const {
    require(std::isfinite(eta) && eta >= 0.0, "dissipation: eta must be finite and >= 0");
    require(std::isfinite(zeta) && zeta >= 0.0, "dissipation: zeta must be finite and >= 0");
    require(std::isfinite(radius) && radius > 1.0,
            "dissipation: radius must exceed 1 (units of r0) so nearest neighbours count");
    require(std::isfinite(isotropy_floor) && isotropy_floor > 0.0 && isotropy_floor < 1.0,
            "dissipation: isotropy_floor must lie in (0, 1)");
    require(std::isfinite(isotropy_full) && isotropy_full > isotropy_floor && isotropy_full <= 1.0,
            "dissipation: isotropy_full must lie in (isotropy_floor, 1]");
    require(particle_eta.size() == particle_zeta.size(),
            "dissipation: particle_eta and particle_zeta must have one entry per particle each");
}

DissipationWeight parse_dissipation_weight(const std::string& name) {
    return parse_enum(dissipation_weight_names, name, "dissipation weight");
}
std::string to_string(DissipationWeight weight) { return name_of(dissipation_weight_names, weight); }

}  // namespace mesotherm
