// Smooth walls: the 9-3 and harmonic wall potentials, their exact Jacobian, the work of a
// moving wall, and a particle resting on a wall under gravity at the analytic height.

#include <gtest/gtest.h>

#include <cmath>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/jacobian_check.hpp"
#include "mesotherm/model.hpp"
#include "mesotherm/simulation.hpp"
#include "support/configurations.hpp"
#include "support/jacobian_checks.hpp"
#include "support/wall_checks.hpp"
#include "support/energy_rates.hpp"

namespace mesotherm {
namespace {

TEST(WallPotential, DerivativesMatchDifferencesAndTheShiftZeroesTheCutoff) {
    for (WallPotential kind : {WallPotential::Lj93, WallPotential::Harmonic}) {
        WallParams wall;
        wall.potential = kind;
        wall.strength = 1.7;
        wall.sigma = 0.9;
        wall.cutoff = 2.0;
        for (double h : {0.6, 0.8, 1.1, 1.9}) {
            const double d = 1e-6;
            const WallEnergy e = wall.energy(h), up = wall.energy(h + d), down = wall.energy(h - d);
            EXPECT_NEAR(e.slope, (up.energy - down.energy) / (2 * d), 1e-7 * (1 + std::abs(e.slope))) << h;
            EXPECT_NEAR(e.curvature, (up.slope - down.slope) / (2 * d), 1e-6 * (1 + std::abs(e.curvature))) << h;
        }
        EXPECT_NEAR(wall.energy(wall.cutoff - 1e-12).energy, 0.0, 1e-9);
        EXPECT_EQ(wall.energy(wall.cutoff + 0.1).slope, 0.0);
    }
    // The 9-3 minimum: dU/dh = 0 at (2/5)^(1/6) sigma.
    WallParams lj;
    lj.sigma = 0.9;
    EXPECT_NEAR(lj.energy(std::pow(0.4, 1.0 / 6.0) * 0.9).slope, 0.0, 1e-12);
}

// A crystal with free y (and z in 3D), a 9-3 wall below it and a harmonic wall above (moving
// down; tilted in 3D), both reaching into it, with dissipation, conduction and gravity on.
System walled_crystal(int dim) {
    LatticeSpec spec = testing::small_spec(dim, dim == 2 ? 5 : 3, true);
    spec.boundary[1] = Boundary::Free;
    if (dim == 3) spec.boundary[2] = Boundary::Free;  // room for a tilted wall
    return testing::disordered_crystal(spec, 0.08, 13, 0.1, 0.8, 0.3);
}

ModelOptions walled_options(const System& s) {
    ModelOptions o = testing::viscous_conducting_options();
    WallParams floor;
    floor.point = Vec3(0.0, s.positions().row(1).minCoeff() - 0.7, 0.0);
    floor.normal = Vec3(0.0, 2.0, 0.0);  // normalised by the model
    floor.sigma = 0.8;
    floor.cutoff = 2.0;
    WallParams lid;
    lid.potential = WallPotential::Harmonic;
    lid.point = Vec3(0.0, s.positions().row(1).maxCoeff() + 0.5, 0.0);
    lid.normal = Vec3(0.0, -1.0, s.dim() == 3 ? 0.3 : 0.0);  // across the free axes (x is periodic)
    lid.velocity = Vec3(0.0, -0.2, 0.05);
    lid.strength = 3.0;
    lid.cutoff = 1.2;
    o.walls = {floor, lid};
    o.gravity = Vec3(0.0, -0.05, 0.0);
    return o;
}

class Walled : public ::testing::TestWithParam<int> {};

TEST_P(Walled, JacobianMatchesFiniteDifferences) {
    const System s = walled_crystal(GetParam());
    Model model(s, walled_options(s));
    const Vector y = model.initial_state();
    testing::expect_each_wall_acts(s, walled_options(s), y);
    for (double t : {0.0, 0.7}) testing::expect_exact_jacobian(model, t, y);
}

TEST_P(Walled, EnergyChangesOnlyByTheWorkOfGravityAndTheMovingWall) {
    const System s = walled_crystal(GetParam());
    Model model(s, walled_options(s));
    const Vector y = model.initial_state();
    const double t = 0.7;
    // The moving wall's energy depends on t itself: energy_rates evaluates H at t +- h.
    const testing::EnergyRates rates = testing::energy_rates(model, t, y);
    const double dH = rates.along_flow, rate = rates.of_flows;
    const EnergyFlows& flows = rates.flows;
    EXPECT_NEAR(dH, rate, 1e-6 * (std::abs(dH) + 1.0)) << "dH/dt " << dH << " flows " << rate;
    // Without the wall's motion its external power is gone: the rate changes.
    const double dt = 1e-7;
    ModelOptions resting = walled_options(s);
    resting.walls[1].velocity = Vec3::Zero();
    resting.gravity = Vec3::Zero();
    Model still(s, resting);
    still.reset_flows(t, y.data());
    still.step_accepted(t + dt, y.data());
    EXPECT_NEAR(still.flows().external_work, 0.0, 1e-20);
    EXPECT_GT(std::abs(flows.external_work), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Walls, Walled, ::testing::Values(2, 3),
                         [](const auto& info) { return std::to_string(info.param) + "D"; });

/// One particle of mass @p m at height @p y0 above a wall at y = 0 (normal +y), under gravity g.
Simulation particle_on_wall(const WallParams& wall, double m, double g, double y0) {
    Box box;
    box.dim = 2;
    box.lo = Vec3(0, -5, 0);
    box.hi = Vec3(10, 10, 0);
    Matrix x(2, 1);
    x << 5.0, y0;
    System system(box, x);
    system.masses()[0] = m;
    ModelOptions options;
    options.walls = {wall};
    options.gravity = Vec3(0.0, -g, 0.0);
    IntegratorOptions integrator;
    integrator.method = Method::ArkodeErk;
    integrator.rtol = 1e-10;
    integrator.atol_position = integrator.atol_velocity = integrator.atol_temperature = 1e-12;
    integrator.max_steps = 1000000;
    return Simulation(system, options, integrator);
}

TEST(WallUnderGravity, ParticleOscillatesAboutTheAnalyticRestHeight) {
    // In contact with a harmonic wall the particle feels m g down and 2 eps (cutoff - h) up: it
    // rests at h* = cutoff - m g / (2 eps) and, released at rest from h*, - a, oscillates as
    // h* - a cos(w t), w = sqrt(2 eps / m), while it stays within the cutoff.
    WallParams wall;
    wall.potential = WallPotential::Harmonic;
    wall.normal = Vec3(0, 1, 0);
    wall.strength = 4.0;
    wall.cutoff = 1.5;
    const double m = 2.0, g = 0.8, amplitude = 0.1;
    const double rest = wall.cutoff - m * g / (2 * wall.strength);
    const double w = std::sqrt(2 * wall.strength / m);
    Simulation still = particle_on_wall(wall, m, g, rest);
    still.advance_to(5.0);
    EXPECT_NEAR(still.positions()(1, 0), rest, 1e-12) << "at rest at h* it stays";
    Simulation sim = particle_on_wall(wall, m, g, rest - amplitude);
    double worst = 0.0;
    for (double t = 0.25; t <= 6.0; t += 0.25) {
        sim.advance_to(t);
        worst = std::max(worst, std::abs(sim.positions()(1, 0) - (rest - amplitude * std::cos(w * t))));
    }
    std::printf("rest height %.6f, largest deviation from h* - a cos(w t): %.2e\n", rest, worst);
    EXPECT_LT(worst, 1e-7);
}

TEST(WallUnderGravity, ParticleDroppedOnA93WallBouncesBackToItsHeight) {
    // The 9-3 wall is conservative: dropped at rest from above the cutoff, the particle comes
    // back to the same height, and H - H(0) (kinetic + wall energy) is the work of gravity. The
    // cutoff at the potential's minimum makes the wall purely repulsive with a continuous force.
    WallParams wall;
    wall.normal = Vec3(0, 1, 0);
    wall.sigma = 1.0;
    wall.cutoff = std::pow(0.4, 1.0 / 6.0);
    const double m = 1.0, g = 0.5, drop = 3.0;
    Simulation sim = particle_on_wall(wall, m, g, drop);
    const double h0 = sim.energy().total();
    double lowest = drop, top_after_bounce = 0.0;
    bool rising = false;
    for (double t = 0.01; t <= 8.0; t += 0.01) {
        sim.advance_to(t);
        const double y = sim.positions()(1, 0);
        lowest = std::min(lowest, y);
        if (sim.velocities()(1, 0) > 0.0) rising = true;
        if (rising) top_after_bounce = std::max(top_after_bounce, y);
        // The flows are the trapezoid rule over the accepted steps: 1e-6 of the work done.
        EXPECT_NEAR(sim.energy().total() - h0, sim.flows().external_work, 1e-6 * (drop * m * g)) << "t " << t;
    }
    EXPECT_TRUE(rising);
    EXPECT_GT(lowest, 0.0);
    // The turning point: U(h) = m g (drop - h), found by bisection on the repulsive core.
    double lo = 0.3, hi = wall.cutoff;
    for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (lo + hi);
        (wall.energy(mid).energy > m * g * (drop - mid) ? lo : hi) = mid;
    }
    std::printf("lowest point %.6f, turning point of U(h) = m g (drop - h): %.6f\n", lowest, lo);
    EXPECT_NEAR(lowest, lo, 2e-3);  // sampled every 0.01: the particle is slow there
    EXPECT_NEAR(top_after_bounce, drop, 1e-4);     // sampled every 0.01 near the apex, where v ~ 0
}

TEST(WallKeys, CaseKeysReadResolveAndCheckTheBoundary) {
    const char* text = R"(
[system]
cells = [4, 4]
boundary = ["periodic", "free"]

[[wall]]
normal = [0.0, 1.0]
point = [0.0, -0.8]
potential = "harmonic"
strength = 2.5
cutoff = 1.2

[[wall]]
normal = [0, -1]
point = [0, 5]
velocity = [0, -0.01]
)";
    const Case c = parse_case(text, "walls.toml");
    ASSERT_EQ(c.model.walls.size(), 2u);
    EXPECT_EQ(c.model.walls[0].potential, WallPotential::Harmonic);
    EXPECT_EQ(c.model.walls[0].strength, 2.5);
    EXPECT_EQ(c.model.walls[1].potential, WallPotential::Lj93);
    EXPECT_EQ(c.model.walls[1].velocity, Vec3(0, -0.01, 0));
    const Case again = parse_case(c.run_text, "resolved.toml");
    ASSERT_EQ(again.model.walls.size(), 2u);
    EXPECT_EQ(again.run_text, c.run_text);
    EXPECT_EQ(again.model.walls[1].point, c.model.walls[1].point);
}

}  // namespace
}  // namespace mesotherm
