#include "mesotherm/physics/potential_params.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

void require_positive(double value, const char* name) {
    require(std::isfinite(value) && value > 0.0,
            std::string("potential parameter '") + name + "' must be positive and finite, got " +
                std::to_string(value));
}

std::string lowercase(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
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
}

PairForm parse_pair_form(const std::string& name) {
    const std::string key = lowercase(name);
    if (key == "lj" || key == "lennard-jones" || key == "lennard_jones") return PairForm::LennardJones;
    if (key == "ostermeyer") return PairForm::Ostermeyer;
    throw Error("unknown pair form '" + name + "' (expected 'lj', 'lennard-jones' or 'ostermeyer')");
}

ManyBodyExponents parse_exponents(const std::string& name) {
    const std::string key = lowercase(name);
    if (key == "calibrated") return ManyBodyExponents::Calibrated;
    if (key == "paper") return ManyBodyExponents::Paper;
    throw Error("unknown many-body exponents '" + name + "' (expected 'calibrated' or 'paper')");
}

MixingMode parse_mixing_mode(const std::string& name) {
    const std::string key = lowercase(name);
    if (key == "constant") return MixingMode::Constant;
    if (key == "linear") return MixingMode::Linear;
    if (key == "first-order" || key == "first_order") return MixingMode::FirstOrder;
    throw Error("unknown mixing mode '" + name + "' (expected 'constant', 'linear' or 'first-order')");
}

}  // namespace mesotherm
