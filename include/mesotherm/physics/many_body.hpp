#pragma once
/// @file many_body.hpp
/// @brief The many-body (liquid) energy per particle V*(n), eqs. (3)-(7).

#include "mesotherm/physics/potential_params.hpp"

namespace mesotherm {

/// V* and its first two n-derivatives at one density.
struct EmbeddingValue {
    double value = 0.0;   ///< V*(n)
    double first = 0.0;   ///< dV*/dn
    double second = 0.0;  ///< d2V*/dn2
};

/// Below this n/n0 each power x^e is replaced by the cubic through 0 that matches it to
/// second order, so an isolated particle (n = 0) has finite V*, V*', V'' for non-integer e.
inline constexpr double kPowerGuard = 0.01;

/// V*(n) = (Z/2) V0 [(n/n0)^a - 2 (n/n0)^b]: minimum -(Z/2) V0 at n = n0.
class ManyBodyEnergy {
public:
    /// Z from the reference lattice of @p dim; (a, b) = (12/p, 6/p) when calibrated with
    /// @p kernel_exponent p, or (12/D, 6/D) for the paper's choice.
    ManyBodyEnergy(const PotentialParams& params, int dim, double kernel_exponent, double reference_density = 1.0);

    /// V*(n), V*'(n), V*''(n) for n >= 0.
    EmbeddingValue evaluate(double n) const;
    double exponent_a() const { return a_; }  ///< repulsive exponent a
    double exponent_b() const { return b_; }  ///< attractive exponent b
    int coordination() const { return Z_; }   ///< Z

private:
    double prefactor_;  // (Z/2) V0
    double n0_;
    double a_;
    double b_;
    int Z_;
};

}  // namespace mesotherm
