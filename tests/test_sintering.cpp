// Sintering of two grains (examples/sintering.toml) against Hopper's exact 2D viscous
// coalescence of two cylinders, the 2D form of Frenkel's law (docs/applications.md, "Sintering
// of two grains"). The finding it pins down: the liquid the grains are in (first-order mixing
// above the liquidus leaves the many-body energy alone) has no surface energy, so once its cut
// surfaces have relaxed nothing drives the neck, and it stops, where the law with the pair
// solid's surface energy would keep it growing. Inside the melting window (0 < alpha(T) < 1) the
// grains do have a surface energy, far above alpha times the solid's, but they are a solid that
// yields: the neck creeps by slips, at about a third of Hopper's rate, and no regime follows it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mesotherm/io/case_file.hpp"
#include "mesotherm/physics/mixing.hpp"
#include "mesotherm/probe.hpp"
#include "mesotherm/simulation.hpp"

namespace mesotherm {
namespace {

const std::string example = std::string(MESOTHERM_SOURCE_DIR) + "/examples/sintering.toml";

/// Hopper (1984, 1990): the section of two coalescing cylinders of radius a is the image of the
/// unit circle under z = R (1 - m^2) zeta / (sqrt(1 + m^2) (1 - m zeta^2)), R = sqrt(2) a (area
/// kept), m from 1 (touching) to 0 (one circle). The neck half-width is x = R (1 - m) / sqrt(1 + m^2)
/// and t(m) = (pi eta R / (2 gamma)) int_m^1 dk / (k sqrt(1 + k^2) K(k)), K the complete elliptic
/// integral of the first kind (modulus k). For small necks x ~ (gamma t / (pi eta)) ln(1/t), the
/// limit Eggers, Lister and Stone (1999) give.
class HopperCoalescence {
public:
    HopperCoalescence(double grain_radius, double gamma, double eta)
        : R_(std::sqrt(2.0) * grain_radius), scale_(M_PI * eta * R_ / (2.0 * gamma)) {}

    double neck(double m) const { return R_ * (1.0 - m) / std::sqrt(1.0 + m * m); }

    /// Time from contact to parameter @p m by Simpson's rule: in u = ln k below k = 1/2 (the
    /// integrand's 1/k), in s = sqrt(1 - k) above (its 1 / ln(1 - k) fall to zero at k = 1).
    double time(double m) const {
        const auto g = [](double k) { return 1.0 / (std::sqrt(1.0 + k * k) * std::comp_ellint_1(k)); };
        const auto in_log = [&](double u) { return g(std::exp(u)); };
        const auto in_root = [&](double s) {
            const double k = 1.0 - s * s;
            return s <= 0.0 ? 0.0 : 2.0 * s * g(k) / k;
        };
        const double split = 0.5;
        if (m >= split) return scale_ * simpson(in_root, 0.0, std::sqrt(1.0 - m));
        return scale_ * (simpson(in_log, std::log(m), std::log(split)) + simpson(in_root, 0.0, std::sqrt(1.0 - split)));
    }

    /// The neck half-width @p dt after the neck was @p x (bisection on m; neck falls with m).
    double neck_after(double x, double dt) const {
        const double m0 = parameter_of_neck(x);
        const double target = time(m0) + dt;
        double lo = 1e-9, hi = m0;  // time falls as m rises
        for (int it = 0; it < 100; ++it) (time(0.5 * (lo + hi)) > target ? lo : hi) = 0.5 * (lo + hi);
        return neck(0.5 * (lo + hi));
    }

private:
    template <class F>
    static double simpson(const F& f, double lo, double hi) {
        const int n = 2000;
        const double h = (hi - lo) / n;
        double sum = f(lo) + f(hi);
        for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(lo + i * h);
        return sum * h / 3.0;
    }
    double parameter_of_neck(double x) const {
        double lo = 0.0, hi = 1.0;
        for (int it = 0; it < 100; ++it) (neck(0.5 * (lo + hi)) > x ? lo : hi) = 0.5 * (lo + hi);
        return 0.5 * (lo + hi);
    }
    double R_, scale_;
};

/// The neck half-width: the narrowest cross-section between the grains' centres of mass, from
/// the particles in a slab 2 r0 wide (their area, at the hex area per particle, over the slab's
/// width), the slab slid in steps of 0.1 over 3 r0 either side of the mid-plane.
double neck_half_width(const Matrix& x, const std::vector<int>& left, const std::vector<int>& right,
                       double area_per_particle) {
    const auto mean_x = [&](const std::vector<int>& grain) {
        double sum = 0.0;
        for (int i : grain) sum += x(0, i);
        return sum / grain.size();
    };
    const double mid = 0.5 * (mean_x(left) + mean_x(right));
    const double slab = 2.0;
    int fewest = static_cast<int>(x.cols());
    for (int k = -30; k <= 30; ++k) {
        const double centre = mid + 0.1 * k;
        int count = 0;
        for (int i = 0; i < x.cols(); ++i) count += std::abs(x(0, i) - centre) < 0.5 * slab;
        fewest = std::min(fewest, count);
    }
    return 0.5 * fewest * area_per_particle / slab;
}

// Late in Hopper's solution the section is a circle of radius R with a cos(2 theta) ripple of
// amplitude m R, and linear Stokes flow damps mode n of a free viscous disc at n gamma / (2 eta R)
// (docs/applications.md derives it): d ln m / dt = -gamma / (eta R) for n = 2. An independent
// check of t(m)'s prefactor and of the quadrature, at small m where K(m) -> pi / 2.
TEST(Sintering, HopperLawEndsAsTheDecayOfAStokesModeTwo) {
    const double a = 10.0, gamma = 1.0, eta = 6.9282;
    const HopperCoalescence hopper(a, gamma, eta);
    const double R = std::sqrt(2.0) * a;
    const double m1 = 1e-3, m2 = 2e-3;
    const double rate = std::log(m2 / m1) / (hopper.time(m1) - hopper.time(m2));
    std::printf("Hopper late rate %.6f, Stokes mode 2 gamma / (eta R) = %.6f\n", rate, gamma / (eta * R));
    EXPECT_NEAR(rate * eta * R / gamma, 1.0, 1e-3);
    EXPECT_NEAR(hopper.neck(1.0), 0.0, 1e-15);             // touching
    EXPECT_NEAR(hopper.neck(0.0), R, 1e-12);               // one circle of the same area
    EXPECT_NEAR(hopper.time(1.0), 0.0, 1e-12);
}

TEST(Sintering, LiquidBranchHasNoSurfaceEnergy) {
    const Case c = load_case(example);
    const SurfaceEnergy pair = probe_surface_energy(c.potential, 2);
    const SurfaceEnergy liquid = probe_liquid_surface_energy(c.potential, 2);
    std::printf("surface energy: pair solid %.6f (unrelaxed %.6f), liquid branch %.3g (unrelaxed %.6f, "
                "largest force left %.2g)\n",
                pair.energy, pair.unrelaxed, liquid.energy, liquid.unrelaxed, liquid.largest_force);
    EXPECT_NEAR(pair.energy, 1.0, 1e-9);       // two broken bonds of V0 per r0 of row, two faces
    EXPECT_GT(liquid.unrelaxed, 0.9);          // the cut liquid does lose kernel weight at its faces
    EXPECT_NEAR(liquid.energy, 0.0, 1e-9);     // but its faces close up until every particle has n0
    EXPECT_LT(liquid.largest_force, 1e-10);

    // In 3D the fcc (100) faces cannot all close up to n0: a small remainder, under 1% of the solid's.
    const SurfaceEnergy pair3 = probe_surface_energy(c.potential, 3);
    const SurfaceEnergy liquid3 = probe_liquid_surface_energy(c.potential, 3);
    std::printf("3D: pair solid %.6f, liquid branch %.6f (unrelaxed %.6f, largest force left %.2g)\n", pair3.energy,
                liquid3.energy, liquid3.unrelaxed, liquid3.largest_force);
    EXPECT_LT(liquid3.largest_force, 1e-10);
    EXPECT_GT(liquid3.energy, 0.0);
    EXPECT_LT(liquid3.energy, 0.01 * pair3.energy);
}

TEST(Sintering, MoltenGrainsStopOnceTheirCutSurfacesHaveRelaxed) {
    const Case c = load_case(example);
    const System system = build_system(c);
    const int dim = c.system.dimension;
    const double T0 = system.temperatures().mean();
    ASSERT_GT(T0, probe_melting(c.potential, dim).liquidus);  // a liquid: alpha = 0
    const ProbeResult bulk = probe_potential(c.potential, dim, T0);
    const double e_liquid = bulk.energy_many;  // V*(n0) per particle
    const double gamma_pair = probe_surface_energy(c.potential, dim).energy;
    const double gamma_liquid = probe_liquid_surface_energy(c.potential, dim).energy;
    const double eta_s = probe_viscosity(c.potential, c.model.dissipation, dim, T0, c.system.mass).shear;
    const double grain_radius = 10.0;  // examples/sintering.toml
    const double area_per_particle = std::sqrt(3.0) / 2.0 * bulk.spacing * bulk.spacing;

    // The left grain holds the contact site (22, 15); the right one dropped its copy.
    std::vector<int> left, right;
    for (int i = 0; i < system.size(); ++i) (system.positions()(0, i) <= 22.0 + 1e-9 ? left : right).push_back(i);
    ASSERT_GT(left.size(), 300u);
    ASSERT_GT(right.size(), 300u);

    Simulation simulation(system, c.model, c.integrator);
    const double n = system.size();
    const double excess0 = simulation.energy().potential - n * e_liquid;
    const double t_end = 20.0;
    std::vector<double> times, necks, excess;
    for (double t = 0.0; t <= t_end + 1e-9; t += 1.0) {
        if (t > 0.0) simulation.advance_to(t);
        times.push_back(t);
        necks.push_back(neck_half_width(simulation.positions(), left, right, area_per_particle));
        excess.push_back(simulation.energy().potential - n * e_liquid);
    }
    // The transient: until 99.9% of the cut surfaces' excess energy has gone into heat.
    std::size_t relaxed = 0;
    while (relaxed + 1 < times.size() && excess[relaxed] > 1e-3 * excess0) ++relaxed;
    ASSERT_LT(relaxed + 5, times.size()) << "the grains' surfaces did not relax by t = " << t_end;

    const double window = t_end - times[relaxed];
    const double measured = necks.back() - necks[relaxed];
    const HopperCoalescence hopper_pair(grain_radius, gamma_pair, eta_s);
    const double law_pair = hopper_pair.neck_after(necks[relaxed], window) - necks[relaxed];
    // Hopper with gamma = 0 is no flow at all: the neck stays.
    const double law_liquid =
        gamma_liquid > 0.0
            ? HopperCoalescence(grain_radius, gamma_liquid, eta_s).neck_after(necks[relaxed], window) - necks[relaxed]
            : 0.0;
    const double tolerance = 0.5 * area_per_particle / 2.0;  // one particle in the estimator's slab
    std::printf("Hopper's 2D law: x = R (1 - m) / sqrt(1 + m^2), t(m) = (pi eta R / 2 gamma) int_m^1 dk / "
                "(k sqrt(1 + k^2) K(k)), R = sqrt(2) a = %.4f, eta_s = %.6f (probe, T = %.3f)\n",
                std::sqrt(2.0) * grain_radius, eta_s, T0);
    std::printf("(Frenkel's 3D form x^2 / a = (3/2) (gamma / eta_s) t with the pair gamma: slope %.4f r0^2 per time)\n",
                1.5 * gamma_pair / eta_s * grain_radius);
    std::printf("neck half-width x: %.3f at t = 0, %.3f at t = %.0f (cut surfaces relaxed: excess energy %.4f of "
                "%.4f left), %.3f at t = %.0f\n",
                necks.front(), necks[relaxed], times[relaxed], excess[relaxed], excess0, necks.back(), t_end);
    std::printf("growth over t = %.0f..%.0f: measured %.3f; law with the liquid's gamma = %.3g: %.3f; with the pair "
                "solid's gamma = %.4f: %.3f; tolerance %.3f (one particle of the estimator)\n",
                times[relaxed], t_end, measured, gamma_liquid, law_liquid, gamma_pair, law_pair, tolerance);

    EXPECT_NEAR(measured, law_liquid, tolerance);                  // the law with the liquid's own gamma
    EXPECT_GT(law_pair, 4.0 * tolerance);                          // the pair's gamma would show, clearly
    EXPECT_LT(std::abs(excess.back()), 1e-3 * excess0);            // no surface energy left to drive the neck
    EXPECT_GT(necks[relaxed], necks.front());                      // the transient does widen the neck
}

// The surface energy of the mixed model at uniform T (probe_surface_energy_at): the pair solid's
// below the solidus, the liquid branch's above the liquidus, and in between far above alpha(T)
// times the solid's, because even a small pair weight stops the faces closing up to n0.
TEST(Sintering, SurfaceEnergyInsideTheMeltingWindowIsFarAboveAlphaTimesTheSolids) {
    const Case c = load_case(example);
    const MeltingProperties melting = probe_melting(c.potential, 2);
    const double gamma_pair = probe_surface_energy(c.potential, 2).energy;
    EXPECT_NEAR(probe_surface_energy_at(c.potential, 2, melting.solidus - 0.01).energy, gamma_pair, 1e-9);
    EXPECT_NEAR(probe_surface_energy_at(c.potential, 2, melting.liquidus + 0.01).energy, 0.0, 1e-9);
    double previous = gamma_pair;
    for (double T : {0.45, 0.46, 0.465, 0.47, 0.474}) {
        const double alpha = pair_weight(c.potential, T).value;
        const SurfaceEnergy mixed = probe_surface_energy_at(c.potential, 2, T);
        std::printf("T = %.3f: alpha %.3g, gamma(T) %.4f (alpha gamma_pair %.3g), shear modulus %.3g, "
                    "largest force left %.2g\n",
                    T, alpha, mixed.energy, alpha * gamma_pair, probe_potential(c.potential, 2, T).shear_mix,
                    mixed.largest_force);
        EXPECT_LT(mixed.largest_force, 1e-10) << "T = " << T;
        EXPECT_LT(mixed.energy, previous) << "T = " << T;  // falls across the window
        // Ten times alpha gamma_pair and more once alpha < 0.1 (0.757 at alpha = 0.058, 0.055 at 8e-5).
        EXPECT_GT(mixed.energy, (alpha < 0.1 ? 10.0 : 1.5) * alpha * gamma_pair) << "T = " << T;
        previous = mixed.energy;
    }
}

// The grains held inside the melting window, at T = 0.465 (alpha = 0.058; the heat capacity
// raised to 1e4 so that the surface energy released, ~50, cannot carry them out of it). The
// probe gives gamma(T) = 0.757, shear modulus alpha G = 1.81 and eta_s = 6.93. Hopper's law with
// these takes the neck from 3.46 at t = 5 (after the cut faces' transient) to 6.41 at t = 40;
// measured: it creeps by slips to 4.33 (growth 0.87 = 0.29 of the law's 2.95) with 94% of the
// surface energy it had at t = 5 (85.9 of 91.2) still there to drive it. Tolerance: the test
// asserts under half of the law's growth (it fails if the neck follows Hopper), at least two
// estimator particles of growth (it fails if the neck stops, as the liquid's does), and more
// than half the surface energy left (the neck is held, not undriven).
TEST(Sintering, GrainsInsideTheMeltingWindowCreepFarSlowerThanHopper) {
    const double T = 0.465;
    const Case c = load_case(example, {"system.temperature=0.465", "heat.capacity=1e4", "run.t_end=40.0"});
    const System system = build_system(c);
    const int dim = c.system.dimension;
    const double alpha = pair_weight(c.potential, T).value;
    ASSERT_GT(alpha, 0.01);
    ASSERT_LT(alpha, 0.2);
    const ProbeResult bulk = probe_potential(c.potential, dim, T);
    const double e_bulk = alpha * bulk.energy_pair + (1.0 - alpha) * bulk.energy_many;
    const double gamma = probe_surface_energy_at(c.potential, dim, T).energy;
    const double eta_s = probe_viscosity(c.potential, c.model.dissipation, dim, T, c.system.mass).shear;
    const double area_per_particle = std::sqrt(3.0) / 2.0 * bulk.spacing * bulk.spacing;
    std::vector<int> left, right;
    for (int i = 0; i < system.size(); ++i) (system.positions()(0, i) <= 22.0 + 1e-9 ? left : right).push_back(i);

    Simulation simulation(system, c.model, c.integrator);
    const double n = system.size();
    const double excess0 = simulation.energy().potential - n * e_bulk;
    const double t_start = 5.0, t_end = 40.0;
    simulation.advance_to(t_start);
    const double neck_start = neck_half_width(simulation.positions(), left, right, area_per_particle);
    const double excess_start = simulation.energy().potential - n * e_bulk;
    simulation.advance_to(t_end);
    const double neck_end = neck_half_width(simulation.positions(), left, right, area_per_particle);
    const double excess_end = simulation.energy().potential - n * e_bulk;
    const double T_end = simulation.temperatures().mean();

    const double measured = neck_end - neck_start;
    const double law = HopperCoalescence(10.0, gamma, eta_s).neck_after(neck_start, t_end - t_start) - neck_start;
    const double particle = 0.5 * area_per_particle / 2.0;  // one particle in the estimator's slab
    std::printf("inside the window, T = %.3f (alpha %.4f, gamma(T) %.4f, shear modulus %.3f, eta_s %.4f; T at "
                "the end %.5f): neck %.3f at t = %.0f -> %.3f at t = %.0f, growth %.3f = %.2f of Hopper's %.3f; "
                "surface energy %.2f at t = 0, %.2f at t = %.0f, %.2f at t = %.0f\n",
                T, alpha, gamma, bulk.shear_mix, eta_s, T_end, neck_start, t_start, neck_end, t_end, measured,
                measured / law, law, excess0, excess_start, t_start, excess_end, t_end);
    ASSERT_LT(std::abs(T_end - T), 1e-3) << "the grains left the temperature they were held at";
    EXPECT_GT(law, 10.0 * particle) << "Hopper's law would not be told apart from the estimator's step";
    EXPECT_LT(measured, 0.5 * law) << "the neck follows Hopper's viscous law (growth " << measured << " of "
                                   << law << "): update docs/applications.md, the model's mushy grains now flow";
    EXPECT_GT(measured, 2.0 * particle) << "the neck no longer creeps (growth " << measured << ")";
    EXPECT_GT(excess_end, 0.5 * excess_start) << "the surface energy is used up: nothing is holding the neck";
}

}  // namespace
}  // namespace mesotherm
