#pragma once
/// @file material.hpp
/// @brief Materials: what sets one body's particles apart from another's (docs/materials.md).
///
/// A material has its own melting (the first-order step of alpha(T)), dissipation times and
/// heat capacity and conductivity. The potential's shape (V0, r0, the pair range, the kernel) is
/// shared, so particles of two materials bond with the same pair potential; what differs is how
/// much of it each keeps: the weight of a bond is the mean of its two particles' alpha, each at
/// its own material's melting temperature. A bond conducts heat at the series (harmonic) mean of
/// its two particles' conductivities. Mass is a particle property (System::masses).

#include <string>

namespace mesotherm {

/// One material's properties; ModelOptions::materials gives it to a group's particles.
struct Material {
    std::string name;           ///< the name a [[body]] gives (for messages)
    double Tm = 0.5;            ///< melting temperature of the first-order step of alpha(T)
    double width = 0.05;        ///< its smoothing width (> 0)
    double eta = 1.0;           ///< shear time of the dissipation (>= 0)
    double zeta = 1.0;          ///< bulk time of the dissipation (>= 0)
    double capacity = 1.0;      ///< heat capacity of each particle (> 0)
    double conductivity = 0.0;  ///< conductance of a bond of length r0 between two of its particles (>= 0)

    /// Throws mesotherm::Error naming the material and the property when a value is out of range.
    void validate() const;
};

/// The particles of System group @p group are of @p material.
struct MaterialAssignment {
    std::string group;   ///< a System group
    Material material;   ///< their material
};

/// The conductance factor of a bond whose particles have conductivities @p a and @p b: the
/// series mean 2ab/(a+b) (two half-bonds in series), @p a itself when both are equal, and 0 when
/// either is 0 (an insulator stops the flux).
inline double bond_conductivity(double a, double b) {
    if (a == b) return a;
    const double sum = a + b;
    return sum > 0.0 ? 2.0 * a * b / sum : 0.0;
}

}  // namespace mesotherm
