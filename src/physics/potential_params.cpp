#include "mesotherm/physics/potential_params.hpp"

#include <cmath>

#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

void require_positive(double value, const char* name) {
    require(std::isfinite(value) && value > 0.0,
            std::string("potential parameter '") + name + "' must be positive and finite, got " +
                std::to_string(value));
}

}  // namespace

void PotentialParams::validate() const {
    require_positive(V0, "V0");
    require_positive(r0, "r0");
    require_positive(pair_cutoff, "pair_cutoff");
    require_positive(kernel_radius, "kernel_radius");
    // The pair minimum must lie before the switching zone (0.8 rc), or phi has no well at r0.
    require(0.8 * pair_cutoff > 1.0,
            "potential parameter 'pair_cutoff' must exceed 1.25 (in units of r0) so the switching "
            "zone starts beyond the pair minimum, got " + std::to_string(pair_cutoff));
    // The kernel must reach the nearest neighbours of the reference lattice, or n0 = 0.
    require(kernel_radius > 1.0,
            "potential parameter 'kernel_radius' must exceed 1 (in units of r0) so the kernel reaches "
            "the nearest neighbours, got " + std::to_string(kernel_radius));
    require(std::isfinite(alpha) && alpha >= 0.0 && alpha <= 1.0,
            "potential parameter 'alpha' must lie in [0, 1], got " + std::to_string(alpha));
    require_positive(Tc, "Tc");
    require(std::isfinite(Tm) && Tm >= 0.0,
            "potential parameter 'Tm' must be non-negative, got " + std::to_string(Tm));
    require_positive(width, "width");
    require(particle_Tm.size() == particle_width.size(),
            "potential: particle_Tm and particle_width must have one entry per particle each");
}

PairForm parse_pair_form(const std::string& name) { return parse_enum(pair_form_names, name, "pair form"); }
ManyBodyExponents parse_exponents(const std::string& name) {
    return parse_enum(exponents_names, name, "many-body exponents");
}
MixingMode parse_mixing_mode(const std::string& name) { return parse_enum(mixing_mode_names, name, "mixing mode"); }
std::string to_string(PairForm form) { return name_of(pair_form_names, form); }
std::string to_string(ManyBodyExponents exponents) { return name_of(exponents_names, exponents); }
std::string to_string(MixingMode mode) { return name_of(mixing_mode_names, mode); }

}  // namespace mesotherm
