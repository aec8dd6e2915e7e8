// Walls on a shape's surface: the signed distance of every shape kind with its derivatives, the
// exact Jacobian and energy balance of a model with shape walls, particles in a container at
// the analytic turning point and on the analytic orbit, and the case keys.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/jacobian_check.hpp"
#include "mesotherm/model.hpp"
#include "mesotherm/simulation.hpp"
#include "support/configurations.hpp"
#include "support/jacobian_checks.hpp"
#include "support/wall_checks.hpp"
#include "support/energy_rates.hpp"
#include "support/test_files.hpp"

namespace mesotherm {
namespace {

constexpr double pi = 3.14159265358979323846;

struct NamedShape {
    std::string name;
    Shape shape;
};

// Every kind in 2D: a polygon with a reflex corner (an L), and compositions of them.
std::vector<NamedShape> shapes_2d() {
    const Shape box = Shape::box(2, Vec3(-1.0, -0.5, 0), Vec3(1.5, 1.0, 0));
    const Shape disc = Shape::ball(2, Vec3(0.3, 0.2, 0), 1.1);
    const Shape ell = Shape::polygon({Vec3(-1, -1, 0), Vec3(1.5, -1, 0), Vec3(1.5, 0, 0), Vec3(0, 0, 0),
                                      Vec3(0, 1.2, 0), Vec3(-1, 1.2, 0)});
    return {{"box", box},
            {"disc", disc},
            {"half_space", Shape::half_space(2, Vec3(0.2, 0.1, 0), Vec3(1.0, 2.0, 0))},
            {"polygon", ell},
            {"union", Shape::union_of({box, Shape::ball(2, Vec3(1.5, 1.0, 0), 0.7)})},
            {"difference", Shape::difference_of({ell, Shape::ball(2, Vec3(0.0, 0.0, 0), 0.5)})}};
}

std::vector<NamedShape> shapes_3d() {
    const Shape box = Shape::box(3, Vec3(-1.0, -0.5, -0.8), Vec3(1.5, 1.0, 0.9));
    const Shape sphere = Shape::ball(3, Vec3(0.3, 0.2, -0.1), 1.1);
    const Shape finite = Shape::cylinder(Vec3(0.1, 0.0, 0.2), Vec3(1.0, 0.5, 2.0), 0.9, 1.6);
    return {{"box", box},
            {"sphere", sphere},
            {"cylinder", finite},
            {"infinite_cylinder", Shape::cylinder(Vec3(0.1, 0.0, 0.2), Vec3(0.3, 1.0, -0.4), 0.8)},
            {"half_space", Shape::half_space(3, Vec3(0.2, 0.1, 0.0), Vec3(1.0, 2.0, -0.5))},
            {"union", Shape::union_of({box, sphere})},
            {"difference", Shape::difference_of({box, finite})}};
}

// Generic points around @p shape: uniform in a box reaching 1.5 past the shapes above.
std::vector<Vec3> generic_points(int dim, int count, unsigned seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> u(-2.5, 3.0);
    std::vector<Vec3> points;
    for (int k = 0; k < count; ++k) {
        Vec3 x = Vec3::Zero();
        for (int a = 0; a < dim; ++a) x[a] = u(random);
        points.push_back(x);
    }
    return points;
}

void expect_derivatives_match_differences(const NamedShape& named, int dim) {
    const double step = 1e-6;
    int inside = 0, outside = 0;
    for (const Vec3& x : generic_points(dim, 60, 17u + unsigned(dim))) {
        const SurfaceDistance d = named.shape.signed_distance(x);
        // The sign says inside or outside.
        EXPECT_EQ(d.value <= 0.0, named.shape.contains(x)) << named.name << " at " << x.transpose();
        (d.value <= 0.0 ? inside : outside) += 1;
        for (int a = 0; a < dim; ++a) {
            Vec3 up = x, down = x;
            up[a] += step;
            down[a] -= step;
            const SurfaceDistance p = named.shape.signed_distance(up), m = named.shape.signed_distance(down);
            EXPECT_NEAR(d.gradient[a], (p.value - m.value) / (2 * step), 1e-7)
                << named.name << " axis " << a << " at " << x.transpose();
            const Vec3 column = (p.gradient - m.gradient) / (2 * step);
            for (int r = 0; r < dim; ++r)
                EXPECT_NEAR(d.hessian(r, a), column[r], 1e-5 * (1.0 + std::abs(column[r])))
                    << named.name << " entry " << r << "," << a << " at " << x.transpose();
        }
        for (int a = dim; a < 3; ++a) EXPECT_EQ(d.gradient[a], 0.0);
    }
    EXPECT_GT(inside, 0) << named.name;
    EXPECT_GT(outside, 0) << named.name;
}

TEST(ShapeDistance, GradientAndHessianMatchDifferencesForEveryKindIn2D) {
    for (const NamedShape& s : shapes_2d()) expect_derivatives_match_differences(s, 2);
}

TEST(ShapeDistance, GradientAndHessianMatchDifferencesForEveryKindIn3D) {
    for (const NamedShape& s : shapes_3d()) expect_derivatives_match_differences(s, 3);
}

// The distance from a polygon's boundary (and a box's) is the nearest of densely sampled
// boundary points, the L's reflex corner included.
TEST(ShapeDistance, PolygonAndBoxDistancesAreTheNearestBoundaryPoint) {
    for (const NamedShape& s : shapes_2d()) {
        if (s.name != "polygon" && s.name != "box") continue;
        std::vector<Vec3> corners = s.shape.vertices;
        if (s.name == "box")
            corners = {s.shape.lo, Vec3(s.shape.hi[0], s.shape.lo[1], 0), s.shape.hi,
                       Vec3(s.shape.lo[0], s.shape.hi[1], 0)};
        std::vector<Vec3> boundary;
        for (std::size_t k = 0; k < corners.size(); ++k)
            for (int j = 0; j < 4000; ++j)
                boundary.push_back(corners[k] + (corners[(k + 1) % corners.size()] - corners[k]) * (j / 4000.0));
        for (const Vec3& x : generic_points(2, 40, 5u)) {
            double nearest = 1e300;
            for (const Vec3& b : boundary) nearest = std::min(nearest, (x - b).norm());
            EXPECT_NEAR(std::abs(s.shape.signed_distance(x).value), nearest, 1e-3) << s.name << " at " << x.transpose();
        }
    }
    // Closed forms: a finite cylinder's rim and end face, a sphere.
    const Shape can = Shape::cylinder(Vec3::Zero(), Vec3(0, 0, 2), 1.0, 2.0);
    EXPECT_NEAR(can.signed_distance(Vec3(4.0, 0.0, 5.0)).value, 5.0, 1e-14);  // rim at (1, 0, 1): (3, 4)
    EXPECT_NEAR(can.signed_distance(Vec3(0.3, 0.2, 0.6)).value, -0.4, 1e-14);  // end face nearest
    EXPECT_NEAR(Shape::ball(3, Vec3(1, 1, 1), 2.0).signed_distance(Vec3(1, 1, 4)).value, 1.0, 1e-14);
}

// A crystal with free boundaries inside a moving harmonic container (2D: a disc joined with a
// box; 3D: a finite cylinder) and below a 9-3 indenter (2D: a triangle with a notch cut by a
// disc; 3D: a sphere joined with a box), both reaching into it, with dissipation, conduction
// and gravity on.
System free_crystal(int dim) {
    return testing::disordered_crystal(testing::small_spec(dim, dim == 2 ? 5 : 3, false), 0.08, 13, 0.1, 0.8, 0.3);
}

ModelOptions shape_walled_options(const System& s) {
    const int dim = s.dim();
    const Matrix& x = s.positions();
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    lo.head(dim) = x.rowwise().minCoeff();
    hi.head(dim) = x.rowwise().maxCoeff();
    const Vec3 middle = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    ModelOptions o = testing::viscous_conducting_options();
    WallParams container;
    container.potential = WallPotential::Harmonic;
    container.strength = 3.0;
    container.cutoff = 1.2;
    container.velocity = Vec3(0.03, -0.02, dim == 3 ? 0.01 : 0.0);
    WallParams indenter;
    indenter.shape.emplace();
    indenter.side = WallSide::Outside;
    indenter.sigma = 0.8;
    indenter.cutoff = 2.0;
    if (dim == 2) {
        const Vec3 tip(middle[0] + 0.2, hi[1] + 0.9, 0.0);
        container.shape = Shape::union_of(
            {Shape::ball(2, middle, half[0] + 0.3),
             Shape::box(2, Vec3(lo[0] - 0.5, lo[1] - 0.4, 0), Vec3(hi[0] + 0.5, middle[1], 0))});
        const Shape triangle =
            Shape::polygon({tip + Vec3(-3, 3, 0), tip, tip + Vec3(3, 3, 0)});
        indenter.shape = Shape::difference_of({triangle, Shape::ball(2, tip, 0.4)});
    } else {
        container.shape = Shape::cylinder(middle, Vec3(0, 0, 1), half[0] + 0.4, 2 * half[2] + 0.8);
        const Vec3 centre(middle[0] + 0.2, hi[1] + 0.7 + 1.5, middle[2] - 0.1);
        indenter.shape = Shape::union_of(
            {Shape::ball(3, centre, 1.5), Shape::box(3, centre + Vec3(-1, 0, -1), centre + Vec3(1, 4, 1))});
    }
    o.walls = {container, indenter};
    o.gravity = Vec3(0.0, -0.05, 0.0);
    return o;
}

class ShapeWalled : public ::testing::TestWithParam<int> {};

TEST_P(ShapeWalled, JacobianMatchesFiniteDifferences) {
    const System s = free_crystal(GetParam());
    Model model(s, shape_walled_options(s));
    const Vector y = model.initial_state();
    testing::expect_each_wall_acts(s, shape_walled_options(s), y);
    for (double t : {0.0, 0.7}) testing::expect_exact_jacobian(model, t, y);
}

TEST_P(ShapeWalled, EnergyChangesOnlyByTheWorkOfGravityAndTheMovingShape) {
    const System s = free_crystal(GetParam());
    Model model(s, shape_walled_options(s));
    const Vector y = model.initial_state();
    const testing::EnergyRates rates = testing::energy_rates(model, 0.7, y);
    EXPECT_NEAR(rates.along_flow, rates.of_flows, 1e-6 * (std::abs(rates.along_flow) + 1.0));
    EXPECT_GT(std::abs(rates.flows.external_work), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(ShapeWalls, ShapeWalled, ::testing::Values(2, 3),
                         [](const auto& info) { return std::to_string(info.param) + "D"; });

// One particle of mass @p m at @p x0 with velocity @p v0 in a free box [0, 10]^D, under gravity g.
Simulation one_particle(const WallParams& wall, int dim, const Vec3& x0, const Vec3& v0, double m, double g) {
    Box box;
    box.dim = dim;
    box.lo = Vec3::Zero();
    box.hi = Vec3::Constant(10.0);
    Matrix x(dim, 1);
    x = x0.head(dim);
    System system(box, x);
    system.masses()[0] = m;
    system.velocities().col(0) = v0.head(dim);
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

// A container: a disc of radius 4 about (5, 5) in 2D, an infinite cylinder along z in 3D.
WallParams container(int dim, WallPotential potential) {
    WallParams wall;
    wall.shape = dim == 2 ? Shape::ball(2, Vec3(5, 5, 0), 4.0) : Shape::cylinder(Vec3(5, 5, 5), Vec3(0, 0, 1), 4.0);
    wall.potential = potential;
    return wall;
}

class Container : public ::testing::TestWithParam<int> {};

TEST_P(Container, ParticleDroppedInsideTurnsAtTheAnalyticPointAndReturnsToItsHeight) {
    // Dropped at rest from y0 on the vertical through the axis, the particle meets the bottom of
    // the container (y = 1) head on: h = y - 1 there, it turns where U(h) = m g (y0 - 1 - h) and
    // climbs back to y0 (the container is conservative: H - H(0) is the work of gravity). The
    // cutoff at the 9-3 minimum makes it purely repulsive.
    const int dim = GetParam();
    WallParams wall = container(dim, WallPotential::Lj93);
    wall.cutoff = std::pow(0.4, 1.0 / 6.0);
    const double m = 1.0, g = 0.5, drop = 6.0;
    Simulation sim = one_particle(wall, dim, Vec3(5.0, drop, 5.0), Vec3::Zero(), m, g);
    const double h0 = sim.energy().total();
    double lowest = drop, top_after_bounce = 0.0;
    bool rising = false;
    for (double t = 0.01; t <= 9.5; t += 0.01) {
        sim.advance_to(t);
        const double y = sim.positions()(1, 0);
        lowest = std::min(lowest, y);
        if (sim.velocities()(1, 0) > 0.0) rising = true;
        if (rising) top_after_bounce = std::max(top_after_bounce, y);
        EXPECT_NEAR(sim.energy().total() - h0, sim.flows().external_work, 1e-6 * (drop * m * g)) << "t " << t;
    }
    EXPECT_TRUE(rising);
    EXPECT_NEAR(sim.positions()(0, 0), 5.0, 1e-9) << "the force stays on the vertical";
    double lo = 0.3, hi = wall.cutoff;  // h of the turning point, by bisection
    for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (lo + hi);
        (wall.energy(mid).energy > m * g * (drop - 1.0 - mid) ? lo : hi) = mid;
    }
    std::printf("%dD: lowest point %.6f, turning point 1 + h of U(h) = m g (y0 - 1 - h): %.6f; back to %.6f\n", dim,
                lowest, 1.0 + lo, top_after_bounce);
    EXPECT_NEAR(lowest, 1.0 + lo, 2e-3);  // sampled every 0.01: the particle is slow there
    EXPECT_NEAR(top_after_bounce, drop, 1e-4);
}

TEST_P(Container, ParticleOrbitsOnTheCircleWhereTheWallGivesTheCentripetalForce) {
    // Without gravity, at distance rho from the axis a harmonic container (h = R - rho) pushes
    // inwards with 2 eps (cutoff - h): moving at v = sqrt(2 eps (cutoff - h) rho / m) along the
    // circle the particle stays on it.
    const int dim = GetParam();
    WallParams wall = container(dim, WallPotential::Harmonic);
    wall.strength = 2.0;
    wall.cutoff = 1.0;
    const double m = 1.5, rho = 3.4, h = 4.0 - rho;
    const double v = std::sqrt(2 * wall.strength * (wall.cutoff - h) * rho / m);
    Simulation sim = one_particle(wall, dim, Vec3(5.0 + rho, 5.0, 5.0), Vec3(0.0, v, 0.0), m, 0.0);
    double worst = 0.0;
    const double period = 2 * pi * rho / v;
    for (int k = 1; k <= 40; ++k) {
        sim.advance_to(period * k / 40.0);
        worst = std::max(worst, std::abs((sim.positions().col(0).head(2) - Eigen::Vector2d(5, 5)).norm() - rho));
    }
    const Eigen::Vector2d back = sim.positions().col(0).head(2);
    std::printf("%dD orbit: largest radius error %.2e, after one period at (%.9f, %.9f)\n", dim, worst, back[0],
                back[1]);
    EXPECT_LT(worst, 1e-7);
    EXPECT_NEAR(back[0], 5.0 + rho, 1e-6);
    EXPECT_NEAR(back[1], 5.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(ShapeWalls, Container, ::testing::Values(2, 3),
                         [](const auto& info) { return std::to_string(info.param) + "D"; });

// A shape along a periodic axis is folded into the box: a particle a whole period away feels
// the same wall, and a shape that reaches past the box there is refused.
TEST(ShapeWallBox, PeriodicAxesFoldPositionsAndRefuseShapesReachingAcross) {
    Box box;
    box.lo = Vec3::Zero();
    box.hi = Vec3(10, 10, 0);
    box.boundary = {Boundary::Periodic, Boundary::Free, Boundary::Free};
    WallParams wall;
    wall.potential = WallPotential::Harmonic;
    wall.shape = Shape::ball(2, Vec3(5, 5, 0), 2.0);
    wall.side = WallSide::Outside;
    wall.cutoff = 1.0;
    EXPECT_NO_THROW(check_wall_fits(wall, box));
    const auto force_at = [&](double x0) {  // one particle at (x0, 5.2)
        Matrix x(2, 1);
        x << x0, 5.2;
        ModelOptions options;
        options.walls = {wall};
        Model model(System(box, x), options);
        const Vector y = model.initial_state();
        return Vec3(model.total_forces(y.data())(0, 0), model.total_forces(y.data())(1, 0), 0.0);
    };
    const Vec3 f = force_at(7.5);
    EXPECT_GT(f[0], 0.1);
    EXPECT_NEAR((force_at(17.5) - f).norm(), 0.0, 1e-12);
    EXPECT_NEAR((force_at(-12.5) - f).norm(), 0.0, 1e-12);
    wall.shape = Shape::ball(2, Vec3(1.5, 5, 0), 2.0);
    EXPECT_THROW(check_wall_fits(wall, box), Error);
    wall.shape = Shape::ball(2, Vec3(5, 5, 0), 2.0);
    wall.velocity = Vec3(0.1, 0.0, 0.0);
    EXPECT_THROW(check_wall_fits(wall, box), Error);
}

// examples/die-wall.toml at three times the billet's speed: the die block (a harmonic wall,
// outside a box minus the slot) stops the rows beside the slot at its face, the middle rows
// enter the slot, no particle gets into the block, and the energy budget closes (the wall is
// conservative and at rest: no work; the example's paper closure makes its defect).
TEST(DieWallExample, TheDieBlockStopsTheRowsBesideTheSlotAndTheMiddleEntersIt) {
    const std::string example = std::string(MESOTHERM_SOURCE_DIR) + "/examples/die-wall.toml";
    Case c = parse_case(testing::case_text_with(example, "velocity = [0.2, 0.0]", "velocity = [0.6, 0.0]"), example);
    ASSERT_EQ(c.model.walls.size(), 1u);
    const Shape die = *c.model.walls[0].shape;
    Simulation sim(build_system(c), c.model, c.integrator);
    const double h0 = sim.energy().total();
    double deepest = 1e300, beside = 0.0, inside = 0.0;  // deepest: the least distance from the block
    for (double t = 1.0; t <= 12.0; t += 1.0) {
        sim.advance_to(t);
        const Matrix& x = sim.positions();
        for (Eigen::Index i = 0; i < x.cols(); ++i) {
            const Vec3 p(x(0, i), x(1, i), 0.0);
            deepest = std::min(deepest, die.signed_distance(p).value);
            const bool in_slot_rows = p[1] > 9.0 && p[1] < 15.0;
            (in_slot_rows ? inside : beside) = std::max(in_slot_rows ? inside : beside, p[0]);
        }
    }
    const EnergyFlows flows = sim.flows();
    const double balance = sim.energy().total() - h0 - flows.supplied() - flows.closure_defect;
    std::printf("front beside the slot %.3f (face 22), in the slot %.3f, least distance from the block %.3f, "
                "H - H0 - supplied - closure defect %.2e (dissipated %.3f)\n",
                beside, inside, deepest, balance, flows.dissipated);
    EXPECT_LT(beside, 22.0);
    EXPECT_GT(inside, 23.0);
    EXPECT_GT(deepest, 0.0);  // no particle was ever inside the block
    EXPECT_NEAR(balance, 0.0, 1e-5 * std::abs(h0));
}

TEST(ShapeWallKeys, CaseKeysReadAndResolve) {
    const char* text = R"(
[system]
cells = [6, 6]
boundary = ["free", "free"]

[[wall]]
shape = {kind = "difference", of = [{kind = "box", lo = [-1.0, -1.0], hi = [7.0, 9.0]},
                                     {kind = "polygon", vertices = [[2.0, 8.0], [4.0, 8.0], [3.0, 10.0]]}]}
potential = "harmonic"
cutoff = 0.8

[[wall]]
shape = {kind = "disc", center = [3.0, 12.0], radius = 1.5}
side = "outside"
velocity = [0.0, -0.05]

[[wall]]
normal = [0.0, 1.0]
point = [0.0, -2.0]
)";
    const Case c = parse_case(text, "shape-walls.toml");
    ASSERT_EQ(c.model.walls.size(), 3u);
    ASSERT_TRUE(c.model.walls[0].shape.has_value());
    EXPECT_EQ(c.model.walls[0].shape->kind, ShapeKind::Difference);
    EXPECT_EQ(c.model.walls[0].side, WallSide::Inside);
    EXPECT_EQ(c.model.walls[1].side, WallSide::Outside);
    EXPECT_EQ(c.model.walls[1].shape->radius, 1.5);
    EXPECT_FALSE(c.model.walls[2].shape.has_value());
    EXPECT_NE(c.run_text.find("side = \"outside\""), std::string::npos) << c.run_text;
    const Case again = parse_case(c.run_text, "resolved.toml");
    EXPECT_EQ(again.run_text, c.run_text);
    ASSERT_EQ(again.model.walls.size(), 3u);
    for (std::size_t k = 0; k < 2; ++k)
        for (const Vec3& x : {Vec3(3.0, 8.5, 0), Vec3(0.5, 4.0, 0), Vec3(3.5, 10.0, 0)})
            EXPECT_EQ(again.model.walls[k].shape->signed_distance(x).value,
                      c.model.walls[k].shape->signed_distance(x).value);
}

}  // namespace
}  // namespace mesotherm
