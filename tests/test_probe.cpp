// probe_potential: zero-pressure spacing and affine moduli on the reference lattice, checked
// against the analytic limits of docs/theory.md, Part I sections 1-3, and against ConservativePotential.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mesotherm/lattice.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/physics/conservative_potential.hpp"
#include "mesotherm/probe.hpp"

namespace mesotherm {
namespace {

/// Nearest-neighbour pair cutoff: the switch zone (0.8 rc .. rc) lies between the first and
/// second shell (hex sqrt(3), fcc sqrt(2)), so the pair solid is the pure nn model.
double nearest_neighbour_cutoff(int dim) { return dim == 2 ? 1.6 : 1.4; }

class ProbeByDimension : public ::testing::TestWithParam<int> {};

TEST_P(ProbeByDimension, CalibratedManyBodyMatchesPairBulkModulusAndHasNoShear) {
    const int dim = GetParam();
    PotentialParams p;
    p.pair_cutoff = nearest_neighbour_cutoff(dim);
    const ProbeResult r = probe_potential(p, dim, 0.0);
    std::printf("dim %d nn cutoff: p = %.5f bulk_pair %.6f bulk_many %.6f shear_pair %.6f shear_many %.3e\n", dim,
                r.kernel_exponent, r.bulk_pair, r.bulk_many, r.shear_pair, r.shear_many);
    EXPECT_NEAR(r.bulk_many / r.bulk_pair, 1.0, 0.01);
    EXPECT_LT(std::abs(r.shear_many / r.shear_pair), 1e-8);
    EXPECT_GT(r.shear_pair, 0.0);
    // Analytic nn pair solid: K = Z phi''(r0) r0^2 / (2 D^2 v0), phi'' = 72 V0 / r0^2.
    const int Z = coordination_number(reference_lattice(dim));
    const double v0 = dim == 2 ? std::sqrt(3.0) / 2.0 : 1.0 / std::sqrt(2.0);
    EXPECT_NEAR(r.bulk_pair, 36.0 * Z / (dim * dim * v0), 1e-9);
}

TEST_P(ProbeByDimension, PaperExponentsScaleTheLiquidBulkModulusByPOverDSquared) {
    const int dim = GetParam();
    PotentialParams p;
    p.pair_cutoff = nearest_neighbour_cutoff(dim);
    p.exponents = ManyBodyExponents::Paper;
    const ProbeResult r = probe_potential(p, dim, 0.0);
    const double expected = std::pow(r.kernel_exponent / dim, 2);
    EXPECT_NEAR(r.bulk_many / r.bulk_pair, expected, 1e-9 * expected);
    EXPECT_GT(std::abs(expected - 1.0), 0.05);  // the defect the calibration removes is real
    EXPECT_LT(std::abs(r.shear_many / r.shear_pair), 1e-8);
}

TEST_P(ProbeByDimension, LongerPairCutoffSoftensThePairSolidBelowTheLiquid) {
    // With a 2.5 r0 cutoff the attractive tails of farther shells lower the pair
    // bulk modulus, which V* (built on the nn well depth and curvature) does not carry: the
    // 1% equality holds only for the nn pair solid. Recorded here, not hidden.
    const int dim = GetParam();
    PotentialParams p;
    p.pair_cutoff = 2.5;
    const ProbeResult r = probe_potential(p, dim, 0.0);
    std::printf("dim %d cutoff 2.5: bulk_many / bulk_pair = %.4f\n", dim, r.bulk_many / r.bulk_pair);
    EXPECT_GT(r.bulk_many / r.bulk_pair, 1.01);
    EXPECT_LT(std::abs(r.shear_many / r.shear_pair), 1e-8);
}

TEST_P(ProbeByDimension, LinearMixingScalesShearByOneMinusTOverTcAndKeepsBulk) {
    const int dim = GetParam();
    PotentialParams p;
    p.pair_cutoff = nearest_neighbour_cutoff(dim);
    p.mixing = MixingMode::Linear;
    p.Tc = 2.0;
    for (double u : {0.0, 0.2, 0.45, 0.7, 0.95}) {
        const ProbeResult r = probe_potential(p, dim, u * p.Tc);
        EXPECT_NEAR(r.shear_mix / r.shear_pair, 1.0 - u, 1e-6) << u;
        EXPECT_NEAR(r.bulk_mix / r.bulk_pair, 1.0, 0.01) << u;
    }
    for (double u : {1.05, 1.5, 3.0}) {
        const ProbeResult r = probe_potential(p, dim, u * p.Tc);
        EXPECT_LT(std::abs(r.shear_mix / r.shear_pair), 1e-8) << u;
        EXPECT_NEAR(r.bulk_mix / r.bulk_pair, 1.0, 0.01) << u;
        EXPECT_NEAR(r.spacing, p.r0, 1e-9) << u;  // pure liquid: minimum at n = n0
    }
}

TEST_P(ProbeByDimension, SpacingIsAPressureMinimumAndAgreesWithThePotentialOnAPeriodicCrystal) {
    const int dim = GetParam();
    PotentialParams p;
    p.pair = PairForm::Ostermeyer;
    p.mixing = MixingMode::Linear;
    p.Tc = 1.0;
    const double T = 0.6;
    const ProbeResult r = probe_potential(p, dim, T);
    ASSERT_TRUE(std::isfinite(r.spacing));
    const ConservativePotential potential(p, dim);
    const auto per_particle = [&](double spacing, double& pair, double& many) {
        LatticeSpec spec;
        spec.kind = reference_lattice(dim);
        spec.cells = dim == 2 ? std::array<int, 3>{8, 5, 1} : std::array<int, 3>{5, 5, 5};
        spec.spacing = spacing;
        const Lattice lattice = make_lattice(spec);
        NeighborList list(potential.cutoff(), 0.1);
        list.build(lattice.box, lattice.positions);
        const Vector temps = Vector::Constant(lattice.positions.cols(), T);
        const PotentialEvaluation e = potential.evaluate(lattice.box, list, lattice.positions, temps);
        const double n = static_cast<double>(lattice.positions.cols());
        pair = e.energy_pair_unweighted / n;
        many = e.energy_many_unweighted / n;
        return e.energy / n;
    };
    double pair = 0, many = 0;
    const double e0 = per_particle(r.spacing, pair, many);
    EXPECT_NEAR(pair, r.energy_pair, 1e-10);
    EXPECT_NEAR(many, r.energy_many, 1e-10);
    const double h = 1e-3 * r.spacing;
    EXPECT_GT(per_particle(r.spacing + h, pair, many), e0);
    EXPECT_GT(per_particle(r.spacing - h, pair, many), e0);
}

/// Ostermeyer pair alone (alpha = 1) with a cutoff @p cutoff in dimension @p dim.
PotentialParams ostermeyer_pair(double cutoff) {
    PotentialParams p;
    p.pair = PairForm::Ostermeyer;
    p.pair_cutoff = cutoff;
    p.mixing = MixingMode::Constant;
    p.alpha = 1.0;
    p.Tc = 1.0;
    return p;
}

TEST_P(ProbeByDimension, OstermeyerPairSpacingFollowsSToTheMinusSixthAndDivergesAtTc) {
    // 2D: the nn cutoff 1.6 keeps r0 s^(-1/6) <= 1.148 r0 (T = 0.9 Tc) before the switch zone
    // (1.28 r0) and the second shell (sqrt(3) r0) beyond rc. In fcc no 20%-switched cutoff can
    // do both (it would need 1.148/0.8 = 1.435 < rc < sqrt(2)); 1.44 r0 leaves the second
    // shell a switched weight of 1e-2 at T = 0, inside the 1% tolerance.
    const int dim = GetParam();
    const PotentialParams p = ostermeyer_pair(dim == 2 ? 1.6 : 1.44);
    for (double u : {0.0, 0.3, 0.5, 0.7, 0.8, 0.9}) {
        const ProbeResult r = probe_potential(p, dim, u);
        const double expected = p.r0 * std::pow(1.0 - u * u, -1.0 / 12.0);
        EXPECT_NEAR(r.spacing / expected, 1.0, 0.01) << u;
        std::printf("dim %d T/Tc %.2f: spacing %.5f, r0 s^(-1/6) %.5f\n", dim, u, r.spacing, expected);
    }
    double previous = probe_potential(p, dim, 0.9).spacing;
    for (double u : {0.93, 0.96, 0.99}) {
        const double a = probe_potential(p, dim, u).spacing;
        EXPECT_GT(a, previous) << u;
        previous = a;
    }
    // No bound crystal at and above Tc: the attraction is gone, the spacing is unbounded.
    EXPECT_TRUE(std::isinf(probe_potential(p, dim, 1.0).spacing));
    EXPECT_TRUE(std::isinf(probe_potential(p, dim, 1.5).spacing));
}

INSTANTIATE_TEST_SUITE_P(HexAndFcc, ProbeByDimension, ::testing::Values(2, 3));

TEST(Probe, MixedOstermeyerModelKeepsItsSpacingAtEveryTemperature) {
    for (int dim : {2, 3}) {
        PotentialParams p;
        p.pair = PairForm::Ostermeyer;
        p.pair_cutoff = nearest_neighbour_cutoff(dim);
        p.mixing = MixingMode::Linear;
        p.Tc = 1.0;
        const double a0 = probe_potential(p, dim, 0.0).spacing;
        double worst = 0.0;
        for (int k = 0; k <= 60; ++k) {
            const double T = 1.5 * k / 60.0;
            const ProbeResult r = probe_potential(p, dim, T);
            ASSERT_TRUE(std::isfinite(r.spacing)) << T;
            worst = std::max(worst, std::abs(r.spacing / a0 - 1.0));
            EXPECT_NEAR(r.spacing / a0, 1.0, 0.02) << "dim " << dim << " T " << T;
        }
        std::printf("dim %d mixed Ostermeyer + liquid: largest spacing change %.4f\n", dim, worst);
    }
}

}  // namespace
}  // namespace mesotherm
