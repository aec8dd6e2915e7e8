#pragma once
/// @file potential_params.hpp
/// @brief Parameters of the conservative potential (docs/theory.md, Part I sections 1-3), a plain struct.

#include <string>
#include <vector>

#include "mesotherm/enum_names.hpp"

namespace mesotherm {

/// Pair potential form.
enum class PairForm {
    LennardJones,  ///< eq. (2): V0 [(r0/r)^12 - 2 (r0/r)^6]
    Ostermeyer     ///< eq. (1): attraction scaled by s(T) = sqrt(1 - (T/Tc)^2), bond uses mean s
};

/// Exponents of the many-body energy V*(n) = (Z/2) V0 [(n/n0)^a - 2 (n/n0)^b].
enum class ManyBodyExponents {
    Calibrated,  ///< (a, b) = (12/p, 6/p), p = -d ln n / d ln(spacing) on the reference lattice
    Paper        ///< (a, b) = (12/D, 6/D): (6, 3) in 2D, (4, 2) in 3D
};

/// How the pair weight alpha(T) (beta = 1 - alpha) depends on temperature.
enum class MixingMode {
    Constant,    ///< alpha fixed
    Linear,      ///< alpha = clamp(1 - T/Tc, 0, 1) (corrected eq. 11)
    FirstOrder   ///< alpha drops 1 -> 0 at Tm, smoothed over width
};

/// Everything that defines E(x, T). Lengths in the units of r0, energies in those of V0.
struct PotentialParams {
    double V0 = 1.0;                          ///< well depth
    double r0 = 1.0;                          ///< equilibrium distance at T = 0
    PairForm pair = PairForm::LennardJones;   ///< pair potential form
    /// Pair range in units of r0, C2 switch on its last 20%. The default keeps only nearest
    /// neighbours (hex and fcc): V* is built on the nearest-neighbour well, so only then is
    /// the liquid's bulk modulus the solid's (a cutoff of 2.5 makes it 1.06 times it in 2D).
    double pair_cutoff = 1.4;
    double kernel_radius = 2.0;               ///< density kernel support R0 in units of r0
    ManyBodyExponents exponents = ManyBodyExponents::Calibrated;  ///< exponents (a, b) of V*(n)
    MixingMode mixing = MixingMode::Constant; ///< how alpha(T) depends on temperature
    double alpha = 1.0;                       ///< pair weight for MixingMode::Constant
    double Tc = 1.0;                          ///< critical temperature (linear mixing, Ostermeyer s(T))
    double Tm = 0.5;                          ///< melting temperature (first-order mixing)
    double width = 0.05;                      ///< smoothing width of the first-order step
    /// Per particle, when particles differ in material (first-order mixing): each one's Tm and
    /// width. The model fills them from ModelOptions::materials (any value set here is replaced);
    /// empty: Tm and width for every particle.
    std::vector<double> particle_Tm, particle_width;

    /// Throws mesotherm::Error naming the parameter when a value is out of range.
    void validate() const;
};

/// The names of the pair forms (case key potential.pair); "lennard-jones" and "lennard_jones" are "lj".
inline constexpr EnumName<PairForm> pair_form_names[] = {{PairForm::LennardJones, "lj"},
                                                         {PairForm::Ostermeyer, "ostermeyer"},
                                                         {PairForm::LennardJones, "lennard-jones", Spelling::Alias},
                                                         {PairForm::LennardJones, "lennard_jones", Spelling::Alias}};
/// The names of the many-body exponent choices (case key potential.exponents).
inline constexpr EnumName<ManyBodyExponents> exponents_names[] = {{ManyBodyExponents::Calibrated, "calibrated"},
                                                                  {ManyBodyExponents::Paper, "paper"}};
/// The names of the mixing modes (case key potential.mixing); "first_order" is "first-order".
inline constexpr EnumName<MixingMode> mixing_mode_names[] = {{MixingMode::Constant, "constant"},
                                                             {MixingMode::Linear, "linear"},
                                                             {MixingMode::FirstOrder, "first-order"},
                                                             {MixingMode::FirstOrder, "first_order", Spelling::Alias}};

/// The value named @p name in pair_form_names; throws mesotherm::Error listing the known names.
PairForm parse_pair_form(const std::string& name);
/// The value named @p name in exponents_names; throws mesotherm::Error listing the known names.
ManyBodyExponents parse_exponents(const std::string& name);
/// The value named @p name in mixing_mode_names; throws mesotherm::Error listing the known names.
MixingMode parse_mixing_mode(const std::string& name);
/// The name of @p form in pair_form_names.
std::string to_string(PairForm form);
/// The name of @p exponents in exponents_names.
std::string to_string(ManyBodyExponents exponents);
/// The name of @p mode in mixing_mode_names.
std::string to_string(MixingMode mode);

}  // namespace mesotherm
