#pragma once
/// @file density_kernel.hpp
/// @brief The local-density kernel K(r) of eq. (8) and lattice sums on the reference lattice.

#include "mesotherm/physics/potential_params.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// Neighbour vectors (D x M, one column per neighbour) of a site of the reference lattice of
/// dimension @p dim (hex or fcc, nearest-neighbour distance 1) out to distance @p radius.
Matrix reference_neighbor_vectors(int dim, double radius);

/// K and its first two r-derivatives at one distance.
struct KernelValue {
    double value = 0.0;   ///< K(r)
    double first = 0.0;   ///< K'(r)
    double second = 0.0;  ///< K''(r)
};

/// Lucy kernel K(r) = c (1 + 3q)(1 - q)^3, q = r / R0, zero for q >= 1. K, K' and K'' vanish at
/// R0 (C2 support). c makes n = sum_j K(r_ij) equal reference_density() = 1 on the reference
/// lattice of spacing r0.
class DensityKernel {
public:
    /// Support R0 = kernel_radius * r0, normalised on the reference lattice of @p dim.
    DensityKernel(const PotentialParams& params, int dim);

    /// K(r), K'(r), K''(r).
    KernelValue evaluate(double r) const;
    /// Support R0.
    double radius() const { return radius_; }
    /// n0, the density of the reference lattice at spacing r0 (1 by the normalisation).
    double reference_density() const { return 1.0; }
    /// p = -d ln n / d ln(spacing) of the reference lattice at spacing r0 (exact lattice sum).
    double exponent() const { return exponent_; }

private:
    double radius_;
    double inverse_radius_;
    double scale_ = 1.0;
    double exponent_ = 0.0;
};

// Defined here so per-bond loops inline it.
inline KernelValue DensityKernel::evaluate(double r) const {
    const double q = r * inverse_radius_;
    if (q >= 1.0) return {};
    const double m = 1.0 - q;
    return {scale_ * (1.0 + 3.0 * q) * m * m * m, scale_ * (-12.0 * q * m * m) * inverse_radius_,
            scale_ * 12.0 * m * (3.0 * q - 1.0) * inverse_radius_ * inverse_radius_};
}

}  // namespace mesotherm
