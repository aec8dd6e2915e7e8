// probe_potential: zero-pressure spacing and affine moduli on the reference lattice, checked
// against the analytic limits of docs/theory.md, Part I sections 1-3, and against ConservativePotential.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mesotherm/lattice.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/physics/conduction.hpp"
#include "mesotherm/physics/density_kernel.hpp"
#include "mesotherm/physics/pair_potential.hpp"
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


// ---- Material constants (docs/theory.md, Part I section 5, "Surface energy", "Melting", "Heat") ----

/// Unrelaxed surface energy of the cut crystal by a hand count of broken bonds: a bond whose
/// normal extent is j layer spacings crosses j cuts; per surface atom of area A_atom,
/// gamma = -(1/(2 A_atom)) sum_{d_n > 0} j(d) phi(|d|) (sum over one atom's neighbours).
double broken_bond_surface_energy(const PotentialParams& p, int dim, double a) {
    const PairPotential pair(p);
    const Matrix d = reference_neighbor_vectors(dim, pair.cutoff() / a);
    const double layer = dim == 2 ? 0.5 * std::sqrt(3.0) : 1.0 / std::sqrt(2.0);  // unit spacing
    const double atom_area = dim == 2 ? a : a * a;
    double sum = 0.0;
    for (Eigen::Index k = 0; k < d.cols(); ++k) {
        const double normal = d(dim - 1, k);
        if (normal <= 1e-12) continue;
        const double r = a * d.col(k).norm();
        if (r < pair.cutoff()) sum += std::round(normal / layer) * pair.terms(r).energy(1.0);
    }
    return -sum / (2.0 * atom_area);
}

TEST_P(ProbeByDimension, NearestNeighbourSurfaceEnergyIsTheBrokenBondCount) {
    // hex (10): 2 of 6 bonds cut per r0 of row -> V0 / r0; fcc (100): 4 of 12 per r0^2 -> 2 V0 / r0^2.
    // With only nearest neighbours every remaining bond stays at r0: nothing relaxes.
    const int dim = GetParam();
    PotentialParams p;
    p.pair_cutoff = nearest_neighbour_cutoff(dim);
    const SurfaceEnergy s = probe_surface_energy(p, dim);
    std::printf("dim %d nn: surface energy %.12f (%s, %d particles)\n", dim, s.energy, s.plane.c_str(), s.particles);
    EXPECT_NEAR(s.energy, dim == 2 ? 1.0 : 2.0, 1e-10);
    EXPECT_NEAR(s.unrelaxed, s.energy, 1e-12);
    EXPECT_LT(s.largest_force, 1e-10);
    EXPECT_NEAR(broken_bond_surface_energy(p, dim, s.spacing), s.energy, 1e-10);
}

TEST_P(ProbeByDimension, LongRangeSurfaceRelaxesBelowTheBrokenBondCount) {
    // With a 2.5 r0 cutoff the surface layers feel unbalanced tails and move: the minimiser
    // must lower the energy of the cut crystal (exact hand count) and leave no force.
    const int dim = GetParam();
    PotentialParams p;
    p.pair_cutoff = 2.5;
    const SurfaceEnergy s = probe_surface_energy(p, dim);
    const double cut = broken_bond_surface_energy(p, dim, s.spacing);
    std::printf("dim %d cutoff 2.5: spacing %.6f unrelaxed %.8f (hand count %.8f) relaxed %.8f, |F| %.1e\n", dim,
                s.spacing, s.unrelaxed, cut, s.energy, s.largest_force);
    EXPECT_NEAR(s.unrelaxed, cut, 1e-9 * cut);
    EXPECT_LT(s.energy, s.unrelaxed - 1e-5 * s.unrelaxed);
    EXPECT_GT(s.energy, 0.95 * s.unrelaxed);
    EXPECT_LT(s.largest_force, 1e-9);
}

TEST_P(ProbeByDimension, FirstOrderMeltsAtTmWithTheClosuresLatentHeat) {
    const int dim = GetParam();
    PotentialParams p;
    p.mixing = MixingMode::FirstOrder;
    p.Tm = 0.45;
    p.width = 0.05;
    p.pair_cutoff = nearest_neighbour_cutoff(dim);
    const MeltingProperties nn = probe_melting(p, dim);
    ASSERT_TRUE(nn.melts);
    EXPECT_NEAR(nn.temperature, 0.45, 1e-9);  // the smootherstep is symmetric about Tm
    EXPECT_DOUBLE_EQ(nn.solidus, 0.425);
    EXPECT_DOUBLE_EQ(nn.liquidus, 0.475);
    EXPECT_NEAR(nn.latent_heat, 0.0, 1e-12);  // V* is built on the nn well: no latent heat

    // Longer pair range: the solid is bound deeper than V*. The closure's heat is the integral
    // of dE/dT over the window at the crystal, evaluated here by ConservativePotential itself.
    p.pair_cutoff = 2.5;
    const MeltingProperties m = probe_melting(p, dim);
    LatticeSpec spec;
    spec.kind = reference_lattice(dim);
    spec.cells = dim == 2 ? std::array<int, 3>{6, 4, 1} : std::array<int, 3>{4, 4, 4};
    spec.spacing = m.spacing;
    const Lattice crystal = make_lattice(spec);
    const ConservativePotential potential(p, dim);
    NeighborList list(potential.cutoff(), 0.1);
    list.build(crystal.box, crystal.positions);
    const int N = static_cast<int>(crystal.positions.cols());
    const auto g = [&](double T) {
        return potential.evaluate(crystal.box, list, crystal.positions, Vector::Constant(N, T))
                   .energy_gradient_T.sum() / N;
    };
    const int intervals = 200;  // Simpson on [solidus, liquidus]
    const double h = (m.liquidus - m.solidus) / intervals;
    double integral = g(m.solidus) + g(m.liquidus);
    for (int k = 1; k < intervals; ++k) integral += (k % 2 ? 4.0 : 2.0) * g(m.solidus + k * h);
    integral *= h / 3.0;
    std::printf("dim %d cutoff 2.5: latent heat %.10f, integral of dE/dT %.10f, Tm %.6f\n", dim, m.latent_heat,
                integral, m.temperature);
    EXPECT_GT(m.latent_heat, 0.1);
    EXPECT_NEAR(m.latent_heat, integral, 1e-8 * m.latent_heat);
    EXPECT_NEAR(m.temperature, 0.45, 1e-9);
}

TEST(ProbeMelting, LinearMixingLosesHalfItsShearAtHalfTcAndAllAtTc) {
    PotentialParams p;
    p.mixing = MixingMode::Linear;
    p.Tc = 0.8;
    const MeltingProperties m = probe_melting(p, 2);
    EXPECT_NEAR(m.temperature, 0.4, 1e-9);  // mu ~ (Tc - T) for the LJ pair
    EXPECT_EQ(m.solidus, 0.0);
    EXPECT_NEAR(m.liquidus, 0.8 * 1.02, 1e-12);
    EXPECT_NEAR(probe_potential(p, 2, m.liquidus).shear_mix, 0.0, 1e-12);
}

TEST(ProbeMelting, ConstantWeightNeverMelts) {
    PotentialParams p;
    p.mixing = MixingMode::Constant;
    p.alpha = 0.7;
    EXPECT_FALSE(probe_melting(p, 2).melts);
    p.pair = PairForm::Ostermeyer;  // the defect THEORY.md names: its solid keeps its shear above Tc
    EXPECT_FALSE(probe_melting(p, 3).melts);
}

/// The long-wave decay rate of T = cos(q x) under `conduct` on a periodic crystal, per q^2.
double measured_diffusivity(const HeatParams& heat, int dim, int cells_x) {
    LatticeSpec spec;
    spec.kind = reference_lattice(dim);
    spec.cells = dim == 2 ? std::array<int, 3>{cells_x, 3, 1} : std::array<int, 3>{cells_x, 4, 4};
    const Lattice crystal = make_lattice(spec);
    const double q = 2.0 * M_PI / crystal.box.length(0);
    const Vector T = (q * crystal.positions.row(0).transpose().array()).cos().matrix();
    NeighborList list(heat.radius, 0.1);
    list.build(crystal.box, crystal.positions);
    const Vector Q = conduct(heat, 1.0, crystal.box, crystal.positions, T, list).heat;
    Eigen::Index i;
    T.maxCoeff(&i);  // a site at the crest, T = 1
    return -Q[i] / (heat.capacity * T[i] * q * q);
}

TEST_P(ProbeByDimension, DiffusivityIsTheLongWaveLimitOfConduction) {
    const int dim = GetParam();
    HeatParams heat;
    heat.capacity = 1.5;
    heat.conductivity = 2.0;
    heat.radius = 2.1;  // second and third shells too: a weighted sum, not the nn closed form
    const ThermalProperties t = probe_thermal(heat, 1.0, dim, 1.0);
    // D(q) = D (1 + b q^2 + ...): Richardson with q and q/2.
    const double coarse = measured_diffusivity(heat, dim, 12), fine = measured_diffusivity(heat, dim, 24);
    const double extrapolated = (4.0 * fine - coarse) / 3.0;
    std::printf("dim %d: diffusivity %.8f, conduction long-wave %.8f\n", dim, t.diffusivity, extrapolated);
    EXPECT_NEAR(extrapolated, t.diffusivity, 1e-3 * t.diffusivity);
    EXPECT_NEAR(t.conductivity, t.diffusivity * t.capacity_per_volume, 1e-12);
    heat.radius = 1.3;  // nearest neighbours only (fcc: the second shell at 1.414 r0 is inside 1.5 r0)
    const int Z = coordination_number(reference_lattice(dim));
    EXPECT_NEAR(probe_thermal(heat, 1.0, dim, 1.0).diffusivity, 2.0 * Z / (2.0 * dim * 1.5), 1e-12);
}

// mu = n w eta with w the particle's share of the potential energy: checked against
// ConservativePotential's per-particle energy and the number density of a periodic crystal.
TEST_P(ProbeByDimension, ViscosityIsDensityTimesWeightTimesEta) {
    const int dim = GetParam();
    PotentialParams p;
    p.mixing = MixingMode::FirstOrder;
    p.pair_cutoff = 2.5;  // e_pair != e_many: the mixed weight depends on alpha(T)
    DissipationParams d;
    d.eta = 3.0;
    d.zeta = 0.5;
    const double T = p.Tm;  // alpha = 1/2
    const ViscosityProperties v = probe_viscosity(p, d, dim, T, 2.0);
    LatticeSpec spec;
    spec.kind = reference_lattice(dim);
    spec.cells = dim == 2 ? std::array<int, 3>{6, 4, 1} : std::array<int, 3>{4, 4, 4};
    spec.spacing = probe_potential(p, dim, T).spacing;
    const Lattice crystal = make_lattice(spec);
    const ConservativePotential potential(p, dim);
    NeighborList list(potential.cutoff(), 0.1);
    list.build(crystal.box, crystal.positions);
    const Vector temperatures = Vector::Constant(crystal.positions.cols(), T);
    const double share = potential.evaluate(crystal.box, list, crystal.positions, temperatures).particle_energy[0];
    const double density = crystal.positions.cols() / crystal.box.volume();
    EXPECT_NEAR(v.weight, std::abs(share), 1e-10);
    EXPECT_NEAR(v.shear, density * std::abs(share) * 3.0, 1e-9);
    EXPECT_NEAR(v.bulk, density * std::abs(share) * 0.5, 1e-9);
    EXPECT_NEAR(v.kinematic, std::abs(share) * 3.0 / 2.0, 1e-10);
    d.weight = DissipationWeight::Unit;
    EXPECT_DOUBLE_EQ(probe_viscosity(p, d, dim, T, 2.0).kinematic, 1.5);  // V0 eta / m
}

}  // namespace
}  // namespace mesotherm
