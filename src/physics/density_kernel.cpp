#include "mesotherm/physics/density_kernel.hpp"

#include <cmath>
#include <vector>

#include "mesotherm/error.hpp"

namespace mesotherm {

Matrix reference_neighbor_vectors(int dim, double radius) {
    require(dim == 2 || dim == 3, "reference lattice needs dimension 2 or 3, got " + std::to_string(dim));
    std::vector<Vec3> found;
    const double limit = radius * (1.0 + 1e-12);
    if (dim == 2) {
        // Hexagonal: i a1 + j a2 with a1 = (1, 0), a2 = (1/2, sqrt(3)/2).
        const int range = static_cast<int>(std::ceil(2.0 * radius / std::sqrt(3.0))) + 1;
        for (int i = -range; i <= range; ++i)
            for (int j = -range; j <= range; ++j) {
                const Vec3 v(i + 0.5 * j, 0.5 * std::sqrt(3.0) * j, 0.0);
                const double r = v.norm();
                if (r > 0.0 && r <= limit) found.push_back(v);
            }
    } else {
        // fcc: integer (i, j, k) with even i + j + k, scaled by 1/sqrt(2) for unit spacing.
        const int range = static_cast<int>(std::ceil(radius * std::sqrt(2.0))) + 1;
        for (int i = -range; i <= range; ++i)
            for (int j = -range; j <= range; ++j)
                for (int k = -range; k <= range; ++k) {
                    if ((i + j + k) % 2 != 0) continue;
                    const Vec3 v = Vec3(i, j, k) / std::sqrt(2.0);
                    const double r = v.norm();
                    if (r > 0.0 && r <= limit) found.push_back(v);
                }
    }
    Matrix vectors(dim, static_cast<Eigen::Index>(found.size()));
    for (std::size_t m = 0; m < found.size(); ++m) vectors.col(static_cast<Eigen::Index>(m)) = found[m].head(dim);
    return vectors;
}

DensityKernel::DensityKernel(const PotentialParams& params, int dim)
    : radius_(params.kernel_radius * params.r0), inverse_radius_(1.0 / radius_) {
    const Matrix neighbors = reference_neighbor_vectors(dim, params.kernel_radius);
    double sum = 0.0, sum_slope = 0.0;
    for (Eigen::Index m = 0; m < neighbors.cols(); ++m) {
        const double r = params.r0 * neighbors.col(m).norm();
        const KernelValue k = evaluate(r);
        sum += k.value;
        sum_slope += k.first * r;
    }
    require(sum > 0.0, "density kernel does not reach any neighbour of the reference lattice");
    scale_ = 1.0 / sum;
    // n(lambda) = sum K(lambda r_k): d ln n / d ln lambda = sum K'(r_k) r_k / sum K(r_k).
    exponent_ = -sum_slope / sum;
}

}  // namespace mesotherm
