// Loads: holds on chosen axes, prescribed values that follow a schedule in t, and the body
// force m g. Each keeps the analytic Jacobian exact and the energy budget closed.

#include <gtest/gtest.h>

#include <cmath>

#include "mesotherm/io/case_file.hpp"
#include "mesotherm/jacobian_check.hpp"
#include "mesotherm/model.hpp"
#include "mesotherm/simulation.hpp"
#include "mesotherm/time_function.hpp"
#include "support/configurations.hpp"
#include "support/jacobian_checks.hpp"
#include "support/energy_rates.hpp"
#include "support/loaded_crystal.hpp"

namespace mesotherm {
namespace {

TEST(TimeFunction, TableIsPiecewiseLinearAndConstantOutsideItsKnots) {
    const TimeFunction f{{1.0, 2.0, 4.0}, {0.5, 1.5, 0.5}};
    EXPECT_DOUBLE_EQ(f.value(0.0), 0.5);
    EXPECT_DOUBLE_EQ(f.value(1.5), 1.0);
    EXPECT_DOUBLE_EQ(f.value(3.0), 1.0);
    EXPECT_DOUBLE_EQ(f.value(9.0), 0.5);
    EXPECT_DOUBLE_EQ(f.rate(0.5), 0.0);
    EXPECT_DOUBLE_EQ(f.rate(1.0), 1.0);   // a knot takes the slope of the segment after it
    EXPECT_DOUBLE_EQ(f.rate(2.0), -0.5);
    EXPECT_DOUBLE_EQ(f.rate(4.0), 0.0);
    const VectorTimeFunction ramp = VectorTimeFunction::ramp(Vec3(0, 0, 0), Vec3(0.4, -0.2, 0), 2.0);
    EXPECT_TRUE(ramp.value(0.5).isApprox(Vec3(0.1, -0.05, 0)));
    EXPECT_TRUE(ramp.rate(1.0).isApprox(Vec3(0.2, -0.1, 0)));
    EXPECT_THROW((TimeFunction{{1.0, 1.0}, {0.0, 1.0}}.validate("f")), Error);
}

using testing::loaded_options;
using testing::loaded_system;
using testing::tight;

struct LoadCase {
    int dim;
    HeatClosure closure;
};

class LoadedModel : public ::testing::TestWithParam<LoadCase> {};

TEST_P(LoadedModel, JacobianMatchesFiniteDifferencesMidRamp) {
    const LoadCase c = GetParam();
    Model model(loaded_system(c.dim), loaded_options(c.closure));
    const Vector y = model.initial_state();
    const double t = 1.3;  // inside every ramp and table segment
    testing::expect_exact_jacobian(model, t, y);
}

TEST_P(LoadedModel, ExplicitAndImplicitPartsSumToTheWholeMidRamp) {
    // The held rows' rates (d/dt of the schedule) go to the explicit part only.
    const LoadCase c = GetParam();
    Model model(loaded_system(c.dim), loaded_options(c.closure));
    const Vector y = model.initial_state();
    const double t = 1.3;
    testing::expect_parts_sum_to_whole(model, t, y);
}

TEST_P(LoadedModel, HeldComponentsFollowTheScheduleAndFreeOnesTheForces) {
    const LoadCase c = GetParam();
    const System system = loaded_system(c.dim);
    const ModelOptions options = loaded_options(c.closure);
    Model model(system, options);
    const Vector y = model.initial_state();
    const StateLayout L = model.layout();
    const double t = 1.3;
    Vector f(y.size());
    model.rhs(t, y.data(), f.data(), RhsPart::Full);
    const Matrix forces = model.total_forces(y.data(), t);
    const std::vector<int>& slider = system.group("bottom").members;
    ASSERT_FALSE(slider.empty());
    for (int i : slider) {
        EXPECT_EQ(L.velocities(y.data())(0, i), 0.0);                  // the ramp's start
        EXPECT_DOUBLE_EQ(L.velocities(f.data())(0, i), 0.3 / 2.0);      // d/dt of the ramp
        EXPECT_DOUBLE_EQ(L.temperatures(y.data())[i], 0.2);
        EXPECT_DOUBLE_EQ(L.temperatures(f.data())[i], 0.4 / 3.0);
        for (int axis = 1; axis < c.dim; ++axis)  // free: F / m, gravity and the group force included
            EXPECT_DOUBLE_EQ(L.velocities(f.data())(axis, i), forces(axis, i) / system.masses()[i]);
    }
    // The free axes carry m g + the group force: the total force minus a model without them.
    ModelOptions unloaded = options;
    unloaded.gravity = Vec3::Zero();
    unloaded.conditions[0].force = Vec3::Zero();
    unloaded.conditions[1].force_schedule = {};
    Model bare(system, unloaded);
    const Matrix load = forces - bare.total_forces(y.data(), t);
    const Vec3 push = options.conditions[1].force_schedule.value(t);
    const std::vector<int>& top = system.group("top").members;
    for (int i = 0; i < system.size(); ++i) {
        Vec3 expected = system.masses()[i] * options.gravity;
        if (std::find(slider.begin(), slider.end(), i) != slider.end()) expected += options.conditions[0].force;
        if (std::find(top.begin(), top.end(), i) != top.end()) expected += push;
        if (std::find(slider.begin(), slider.end(), i) != slider.end()) expected[0] = 0.0;  // taken by the holder
        for (int axis = 0; axis < c.dim; ++axis) EXPECT_NEAR(load(axis, i), expected[axis], 1e-12) << i;
    }
}

TEST_P(LoadedModel, EnergyChangesOnlyByTheBoundaryFlowsMidRamp) {
    // dH/dt along f equals the flow rates: the holder's (m a - F) . v on held components and
    // (c + dE/dT) T' - P on ramped reservoirs, the external work of the loads and of gravity.
    const LoadCase c = GetParam();
    Model model(loaded_system(c.dim), loaded_options(c.closure));
    Vector y = model.initial_state();
    const StateLayout L = model.layout();
    const double t = 1.3;
    // Mid-ramp state: the held values as the schedule has them at t, free velocities nonzero.
    for (int i : model.system().group("bottom").members) {
        L.velocities(y.data())(0, i) = 0.3 * t / 2.0;
        L.temperatures(y.data())[i] = 0.2 + 0.4 * t / 3.0;
    }
    const testing::EnergyRates rates = testing::energy_rates(model, t, y);
    const double dH = rates.along_flow, rate = rates.of_flows;
    const EnergyFlows& flows = rates.flows;
    EXPECT_GT(std::abs(flows.prescribed_work), 0.0);
    EXPECT_GT(std::abs(flows.external_work), 0.0);
    EXPECT_NEAR(dH, rate, 1e-6 * (std::abs(dH) + 1.0)) << "dH/dt " << dH << " flows " << rate;
}

INSTANTIATE_TEST_SUITE_P(Loads, LoadedModel,
                         ::testing::Values(LoadCase{2, HeatClosure::Consistent}, LoadCase{2, HeatClosure::Paper},
                                           LoadCase{3, HeatClosure::Consistent}),
                         [](const auto& info) {
                             return std::to_string(info.param.dim) + "D" +
                                    (info.param.closure == HeatClosure::Consistent ? "Consistent" : "Paper");
                         });

class Slider : public ::testing::TestWithParam<Method> {};

TEST_P(Slider, HeldOnXFollowsTheRampWhileYMoves) {
    // The slider's x velocity follows the ramp 0 -> 0.3 over t in [0, 2] (its rate is the ramp's
    // slope, a constant per segment), so its x position is the integral: 0.15 t^2 / 2 during the
    // ramp, then 0.3 (t - 1). Its y velocity is free and moves under the load. The held values
    // are integrated like any other (their rates are exact): at rtol 1e-8 they stay within 1e-9
    // of the schedule, after the knot at t = 2 too, because Simulation::advance_to stops at the
    // knot and starts afresh there, the held rates at each end being the segment's (measured
    // after the knot: speed 5e-15, travel 6e-13 with BDF; before that fix a step across the
    // knot left 1.8e-7 with BDF and 2e-6 with IMEX).
    const System system = loaded_system(2);
    const ModelOptions options = loaded_options(HeatClosure::Consistent);
    Simulation sim(system, options, tight(GetParam()));
    const std::vector<int>& slider = system.group("bottom").members;
    for (const double t : {1.0, 2.5, 3.5}) {
        sim.advance_to(t);
        const double speed = options.conditions[0].velocity_at(t)[0];
        const double travelled = t <= 2.0 ? 0.075 * t * t : 0.3 * (t - 1.0);
        std::printf("t %.1f: slider speed error %.2e, travel error %.2e, temperature error %.2e\n", t,
                    std::abs(sim.velocities()(0, slider[0]) - speed),
                    std::abs(sim.positions()(0, slider[0]) - system.positions()(0, slider[0]) - travelled),
                    std::abs(sim.temperatures()[slider[0]] - options.conditions[0].temperature_at(t)));
        const Matrix x = sim.positions(), v = sim.velocities();
        for (int i : slider) {
            const double tolerance = 1e-9;
            EXPECT_NEAR(v(0, i), speed, tolerance) << "t " << t;
            EXPECT_NEAR(x(0, i) - system.positions()(0, i), travelled, tolerance) << "t " << t;
            EXPECT_NEAR(sim.temperatures()[i], options.conditions[0].temperature_at(t), tolerance) << "t " << t;
        }
        double free_speed = 0.0;
        for (int i : slider) free_speed = std::max(free_speed, std::abs(v(1, i)));
        EXPECT_GT(free_speed, 1e-3) << "the free y components must move, t " << t;
    }
}

INSTANTIATE_TEST_SUITE_P(Loads, Slider, ::testing::Values(Method::CvodeBdf, Method::ArkodeImex),
                         [](const auto& info) { return to_string(info.param) == "cvode-bdf" ? "CvodeBdf" : "ArkodeImex"; });

TEST(Loads, EnergyBudgetClosesUnderGravityAndScheduledLoads) {
    // H(t) - H(0) = reservoir heat + holders' work + work of the loads and of gravity, to the
    // integrator's tolerance, through the ramps and the table's kink.
    const System system = loaded_system(2);
    const ModelOptions options = loaded_options(HeatClosure::Consistent);
    Simulation sim(system, options, tight(Method::CvodeBdf));
    const double h0 = sim.energy().total();
    sim.advance_to(3.0);
    const EnergyFlows flows = sim.flows();
    const double change = sim.energy().total() - h0;
    std::printf("H change %.6e, supplied %.6e (external %.4e, prescribed %.4e, reservoir %.4e)\n", change,
                flows.supplied(), flows.external_work, flows.prescribed_work, flows.reservoir_heat);
    EXPECT_GT(std::abs(flows.external_work), 1e-3);
    EXPECT_NEAR(change, flows.supplied(), 1e-5 * (std::abs(flows.reservoir_heat) + std::abs(flows.prescribed_work) +
                                                  std::abs(flows.external_work)));
}

TEST(Loads, AFreeParticleFallsAsHalfGTSquared) {
    Box box;
    box.dim = 2;
    box.lo = Vec3(0, 0, 0);
    box.hi = Vec3(10, 10, 0);
    Matrix x(2, 1);
    x << 5.0, 8.0;
    System system(box, x);
    system.masses()[0] = 2.5;
    ModelOptions options;
    options.gravity = Vec3(0.01, -0.2, 0.0);
    // Fourth-order Runge-Kutta integrates x'' = g (a quadratic in t) without truncation error.
    Simulation sim(system, options, tight(Method::ArkodeErk));
    sim.advance_to(3.0);
    const Vec3 expected = Vec3(5.0, 8.0, 0.0) + 0.5 * options.gravity * 9.0;
    EXPECT_NEAR(sim.positions()(0, 0), expected[0], 1e-12);
    EXPECT_NEAR(sim.positions()(1, 0), expected[1], 1e-12);
    EXPECT_NEAR(sim.velocities()(1, 0), -0.6, 1e-12);
    // Its work m g . dx is the kinetic energy gained.
    EXPECT_NEAR(sim.flows().external_work, 0.5 * 2.5 * sim.velocities().col(0).squaredNorm(), 1e-8);
}

TEST(Loads, HoldAxesOnNoAxisIsRejected) {
    ModelOptions options;
    GroupCondition g;
    g.group = "all";
    g.hold_velocity = true;
    g.hold_axes = {{false, false, false}};
    options.conditions = {g};
    EXPECT_THROW(options.validate(), Error);
}

const char* const loaded_case = R"(
[system]
cells = [6, 4]
gravity = [0.0, -0.02]

[[group]]
name = "slider"
region = {hi = [inf, 1.0]}
velocity = [0.4, 0.0]
hold_axes = ["x"]
velocity_ramp = {from = [0.1, 0.0], time = 2.0}
force = [0.0, -0.3]
temperature_table = {t = [0.0, 1.0, 4.0], values = [0.1, 0.3, 0.2]}

[[group]]
name = "top"
region = {lo = [-inf, 3.0]}
force = [0.05, -0.1]
force_ramp = {from = [0.0, 0.0], time = 1.5}
)";

void expect_same_schedule(const VectorTimeFunction& a, const VectorTimeFunction& b) {
    EXPECT_EQ(a.times, b.times);
    ASSERT_EQ(a.values.size(), b.values.size());
    for (std::size_t k = 0; k < a.values.size(); ++k) EXPECT_EQ(a.values[k], b.values[k]);
}

TEST(LoadKeys, CaseKeysReadAndResolveBackToTheSameLoads) {
    const Case c = parse_case(loaded_case, "loads.toml");
    ASSERT_EQ(c.model.conditions.size(), 2u);
    const GroupCondition& slider = c.model.conditions[0];
    EXPECT_TRUE(slider.hold_velocity);
    EXPECT_TRUE(slider.hold_axes[0]);
    EXPECT_FALSE(slider.hold_axes[1]);
    EXPECT_TRUE(slider.velocity_at(1.0).isApprox(Vec3(0.25, 0.0, 0.0)));
    EXPECT_TRUE(slider.velocity_at(5.0).isApprox(Vec3(0.4, 0.0, 0.0)));
    EXPECT_TRUE(slider.hold_temperature);
    EXPECT_DOUBLE_EQ(slider.temperature_at(2.5), 0.25);
    EXPECT_EQ(slider.force, Vec3(0.0, -0.3, 0.0));
    const GroupCondition& top = c.model.conditions[1];
    EXPECT_TRUE(top.force_at(0.75).isApprox(Vec3(0.025, -0.05, 0.0)));
    EXPECT_EQ(c.model.gravity, Vec3(0.0, -0.02, 0.0));
    // resolve writes ramps as ramps and tables as tables; reading that back gives the same loads.
    EXPECT_NE(c.run_text.find("velocity_ramp = {from = [0.1, 0.0], time = 2.0}"), std::string::npos) << c.run_text;
    EXPECT_NE(c.run_text.find("temperature_table = {t = [0.0, 1.0, 4.0]"), std::string::npos) << c.run_text;
    EXPECT_NE(c.run_text.find("hold_axes = [\"x\"]"), std::string::npos) << c.run_text;
    const Case again = parse_case(c.run_text, "resolved.toml");
    ASSERT_EQ(again.model.conditions.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
        const GroupCondition &a = c.model.conditions[k], &b = again.model.conditions[k];
        EXPECT_EQ(a.hold_velocity, b.hold_velocity);
        EXPECT_EQ(a.hold_axes, b.hold_axes);
        EXPECT_EQ(a.velocity, b.velocity);
        EXPECT_EQ(a.force, b.force);
        EXPECT_EQ(a.hold_temperature, b.hold_temperature);
        EXPECT_EQ(a.temperature, b.temperature);
        expect_same_schedule(a.velocity_schedule, b.velocity_schedule);
        expect_same_schedule(a.force_schedule, b.force_schedule);
        EXPECT_EQ(a.temperature_schedule.times, b.temperature_schedule.times);
        EXPECT_EQ(a.temperature_schedule.values, b.temperature_schedule.values);
    }
    EXPECT_EQ(again.model.gravity, c.model.gravity);
    EXPECT_EQ(again.run_text, c.run_text);
}

}  // namespace
}  // namespace mesotherm
