#pragma once
/// @file potential_params.hpp
/// @brief Parameters of the conservative potential (docs/theory.md, Part I sections 1-3), a plain struct.

#include <string>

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

    /// Throws mesotherm::Error naming the parameter when a value is out of range.
    void validate() const;
};

/// Parses "lj"/"lennard-jones" and "ostermeyer"; throws mesotherm::Error otherwise.
PairForm parse_pair_form(const std::string& name);
/// Parses "calibrated" and "paper".
ManyBodyExponents parse_exponents(const std::string& name);
/// Parses "constant", "linear" and "first-order".
MixingMode parse_mixing_mode(const std::string& name);

}  // namespace mesotherm
