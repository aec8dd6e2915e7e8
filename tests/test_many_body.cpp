// The density kernel (eq. 8) on the reference lattices and the many-body energy V*(n)
// (eqs. 3-7): normalisation, the kernel exponent p, C2 support, the n -> 0 guard.
#include <gtest/gtest.h>

#include <cmath>

#include "mesotherm/lattice.hpp"
#include "mesotherm/physics/density_kernel.hpp"
#include "mesotherm/physics/many_body.hpp"

namespace mesotherm {
namespace {

int count_within(const Matrix& vectors, double lo, double hi) {
    int count = 0;
    for (Eigen::Index m = 0; m < vectors.cols(); ++m) {
        const double r = vectors.col(m).norm();
        if (r > lo && r < hi) ++count;
    }
    return count;
}

TEST(ReferenceLattice, ShellsHaveTheRightMultiplicities) {
    const Matrix hex = reference_neighbor_vectors(2, 2.01);
    EXPECT_EQ(count_within(hex, 0.99, 1.01), coordination_number(reference_lattice(2)));
    EXPECT_EQ(count_within(hex, 1.73, 1.74), 6);   // sqrt(3)
    EXPECT_EQ(count_within(hex, 1.99, 2.01), 6);   // 2
    const Matrix fcc = reference_neighbor_vectors(3, 1.75);
    EXPECT_EQ(count_within(fcc, 0.99, 1.01), coordination_number(reference_lattice(3)));
    EXPECT_EQ(count_within(fcc, 1.41, 1.42), 6);   // sqrt(2)
    EXPECT_EQ(count_within(fcc, 1.73, 1.74), 24);  // sqrt(3)
    // Every lattice vector's negative is a lattice vector: sums of odd functions vanish.
    EXPECT_LT(hex.rowwise().sum().norm(), 1e-12);
    EXPECT_LT(fcc.rowwise().sum().norm(), 1e-12);
}

double lattice_density(const DensityKernel& kernel, int dim, double spacing) {
    const Matrix v = reference_neighbor_vectors(dim, kernel.radius() / spacing + 1.0);
    double n = 0.0;
    for (Eigen::Index m = 0; m < v.cols(); ++m) n += kernel.evaluate(spacing * v.col(m).norm()).value;
    return n;
}

class KernelOnLattice : public ::testing::TestWithParam<int> {};

TEST_P(KernelOnLattice, IsNormalisedAndItsExponentIsTheLogSlope) {
    const int dim = GetParam();
    PotentialParams p;
    p.r0 = 1.3;
    const DensityKernel kernel(p, dim);
    EXPECT_NEAR(lattice_density(kernel, dim, p.r0), kernel.reference_density(), 1e-13);
    const double h = 1e-5;
    const double slope = (std::log(lattice_density(kernel, dim, p.r0 * std::exp(h))) -
                          std::log(lattice_density(kernel, dim, p.r0 * std::exp(-h)))) / (2 * h);
    EXPECT_NEAR(kernel.exponent(), -slope, 1e-8);
    std::printf("kernel exponent p (dim %d, R0 = 2 r0): %.6f\n", dim, kernel.exponent());
}

INSTANTIATE_TEST_SUITE_P(HexAndFcc, KernelOnLattice, ::testing::Values(2, 3));

TEST(DensityKernel, LucyOnHexAtTwoR0HasTheTheoryExponent) {
    const DensityKernel kernel(PotentialParams{}, 2);
    EXPECT_NEAR(kernel.exponent(), 2.84, 0.005);  // docs/theory.md, Part I section 2
}

TEST(DensityKernel, IsC2AtItsSupportAndDerivativesMatchFiniteDifferences) {
    const DensityKernel kernel(PotentialParams{}, 3);
    const double R0 = kernel.radius();
    const KernelValue edge = kernel.evaluate(R0 * (1.0 - 1e-7));
    EXPECT_NEAR(edge.value, 0.0, 1e-18);
    EXPECT_NEAR(edge.first, 0.0, 1e-12);
    EXPECT_NEAR(edge.second, 0.0, 1e-6);
    const KernelValue outside = kernel.evaluate(R0 * 1.001);
    EXPECT_EQ(outside.value, 0.0);
    EXPECT_EQ(outside.second, 0.0);
    for (double r : {0.1, 0.7, 1.0, 1.6, 1.95}) {
        const double h = 1e-6;
        const KernelValue k = kernel.evaluate(r);
        const KernelValue kp = kernel.evaluate(r + h), km = kernel.evaluate(r - h);
        EXPECT_NEAR(k.first, (kp.value - km.value) / (2 * h), 1e-8);
        EXPECT_NEAR(k.second, (kp.first - km.first) / (2 * h), 1e-7);
    }
}

TEST(ManyBodyEnergy, MinimumIsMinusHalfZV0AtN0WithZeroSlope) {
    for (int dim : {2, 3})
        for (ManyBodyExponents exps : {ManyBodyExponents::Calibrated, ManyBodyExponents::Paper}) {
            PotentialParams p;
            p.V0 = 1.3;
            p.exponents = exps;
            const DensityKernel kernel(p, dim);
            const ManyBodyEnergy many(p, dim, kernel.exponent());
            const int Z = coordination_number(reference_lattice(dim));
            const EmbeddingValue v = many.evaluate(1.0);
            EXPECT_NEAR(v.value, -0.5 * Z * p.V0, 1e-13);
            EXPECT_EQ(v.first, 0.0);  // a = 2b exactly
            const double b = exps == ManyBodyExponents::Paper ? 6.0 / dim : 6.0 / kernel.exponent();
            EXPECT_NEAR(many.exponent_b(), b, 1e-15);
            EXPECT_DOUBLE_EQ(many.exponent_a(), 2.0 * b);
            // V*'' (n0) = (Z/2) V0 2 b^2 / n0^2.
            EXPECT_NEAR(v.second, Z * p.V0 * b * b, 1e-12);
        }
}

TEST(ManyBodyEnergy, DerivativesMatchFiniteDifferencesAcrossTheGuard) {
    PotentialParams p;
    const DensityKernel kernel(p, 3);
    const ManyBodyEnergy many(p, 3, kernel.exponent());
    EXPECT_LT(many.exponent_b(), 2.0);  // the 3D calibrated b makes n^(b-2) singular at 0
    for (double n : {0.0031, 0.0099, 0.0101, 0.2, 0.9, 1.0, 1.3}) {
        const double h = 1e-7 * std::max(n, 0.01);
        const EmbeddingValue v = many.evaluate(n), vp = many.evaluate(n + h), vm = many.evaluate(n - h);
        EXPECT_NEAR(v.first, (vp.value - vm.value) / (2 * h), 1e-6 * (1 + std::abs(v.first))) << n;
        EXPECT_NEAR(v.second, (vp.first - vm.first) / (2 * h), 1e-5 * (1 + std::abs(v.second))) << n;
    }
    const double g = kPowerGuard, eps = 1e-10;
    const EmbeddingValue below = many.evaluate(g - eps), above = many.evaluate(g + eps);
    EXPECT_NEAR(below.value, above.value, 1e-9);
    EXPECT_NEAR(below.first, above.first, 1e-7);
    EXPECT_NEAR(below.second, above.second, 1e-4);
}

TEST(ManyBodyEnergy, IsolatedParticleIsFiniteAndZero) {
    for (int dim : {2, 3}) {
        PotentialParams p;
        const DensityKernel kernel(p, dim);
        const ManyBodyEnergy many(p, dim, kernel.exponent());
        const EmbeddingValue v = many.evaluate(0.0);
        EXPECT_EQ(v.value, 0.0);
        EXPECT_TRUE(std::isfinite(v.first));
        EXPECT_TRUE(std::isfinite(v.second));
    }
}

}  // namespace
}  // namespace mesotherm
