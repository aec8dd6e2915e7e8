// Rigid groups: members that translate as one body, driven by the sum of the forces on them
// (the rest of the system's and the applied ones) over the sum of their masses. The Jacobian
// stays exact, the energy budget closed, and a lone body follows Newton's law for one mass.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/run.hpp"
#include "mesotherm/jacobian_check.hpp"
#include "mesotherm/model.hpp"
#include "mesotherm/simulation.hpp"
#include "support/configurations.hpp"
#include "support/jacobian_checks.hpp"
#include "support/energy_rates.hpp"
#include "support/loaded_crystal.hpp"
#include "support/test_files.hpp"

namespace mesotherm {
namespace {

bool contains(const std::vector<int>& members, int i) {
    return std::find(members.begin(), members.end(), i) != members.end();
}

double mass_of(const System& system, const std::vector<int>& members) {
    double mass = 0.0;
    for (int i : members) mass += system.masses()[i];
    return mass;
}

// The loaded crystal (support/loaded_crystal.hpp) with its slider rigid on the axes it does not
// hold (y, and z in 3D) under its normal load, and its top a rigid piston under the scheduled force.
ModelOptions rigid_options(HeatClosure closure) {
    ModelOptions o = testing::loaded_options(closure);
    o.conditions[0].rigid = true;  // on y (and z): the axes hold_axes leaves free
    o.conditions[1].rigid = true;
    return o;
}

struct RigidCase {
    int dim;
    HeatClosure closure;
};

using testing::tight;

class RigidModel : public ::testing::TestWithParam<RigidCase> {};

TEST_P(RigidModel, JacobianMatchesFiniteDifferencesMidRamp) {
    // A rigid row is the sum of the members' force rows over M: a wrong sum, scale or
    // pattern shows as a v-block error here (and in the product, block "Jv").
    const RigidCase c = GetParam();
    Model model(testing::loaded_system(c.dim), rigid_options(c.closure));
    const Vector y = model.initial_state();
    const double t = 1.3;
    testing::expect_exact_jacobian(model, t, y);
}

TEST_P(RigidModel, ExplicitAndImplicitPartsSumToTheWhole) {
    const RigidCase c = GetParam();
    Model model(testing::loaded_system(c.dim), rigid_options(c.closure));
    const Vector y = model.initial_state();
    const double t = 1.3;
    testing::expect_parts_sum_to_whole(model, t, y);
}

TEST_P(RigidModel, MembersStartAtTheMeanVelocityAndShareTheBodysAcceleration) {
    const RigidCase c = GetParam();
    const System system = testing::loaded_system(c.dim);
    Model model(system, rigid_options(c.closure));
    const Vector y = model.initial_state();
    const StateLayout L = model.layout();
    const double t = 1.3;
    Vector f(y.size());
    model.rhs(t, y.data(), f.data(), RhsPart::Full);
    const Matrix forces = model.total_forces(y.data(), t);
    for (const char* name : {"bottom", "top"}) {
        const std::vector<int>& members = system.group(name).members;
        ASSERT_GT(members.size(), 1u) << name;
        const double mass = mass_of(system, members);
        const int first_rigid_axis = std::string(name) == "bottom" ? 1 : 0;  // the slider is held on x
        for (int axis = first_rigid_axis; axis < c.dim; ++axis) {
            double momentum = 0.0, force = 0.0;
            for (int i : members) {
                momentum += system.masses()[i] * system.velocities()(axis, i);
                force += forces(axis, i);
            }
            EXPECT_GT(std::abs(force), 1e-3) << name << " axis " << axis;
            for (int i : members) {
                EXPECT_NEAR(L.velocities(y.data())(axis, i), momentum / mass, 1e-14) << name;
                EXPECT_NEAR(L.velocities(f.data())(axis, i), force / mass, 1e-12) << name << " axis " << axis;
            }
        }
    }
    // The slider's x rows still follow its ramp; particles of no rigid group move as F / m.
    const std::vector<int>& slider = system.group("bottom").members;
    const std::vector<int>& top = system.group("top").members;
    for (int i : slider) EXPECT_DOUBLE_EQ(L.velocities(f.data())(0, i), 0.3 / 2.0);
    for (int i = 0; i < system.size(); ++i) {
        if (contains(slider, i) || contains(top, i)) continue;
        for (int axis = 0; axis < c.dim; ++axis)
            EXPECT_DOUBLE_EQ(L.velocities(f.data())(axis, i), forces(axis, i) / system.masses()[i]);
    }
}

TEST_P(RigidModel, EnergyChangesOnlyByTheBoundaryFlowsMidRamp) {
    // The members' constraint forces m_i a - F_i sum to zero along a rigid axis, where the
    // members share one velocity: they do no work, and dH/dt is the flows' rate as without them.
    const RigidCase c = GetParam();
    Model model(testing::loaded_system(c.dim), rigid_options(c.closure));
    Vector y = model.initial_state();
    const StateLayout L = model.layout();
    const double t = 1.3;
    for (int i : model.system().group("bottom").members) {
        L.velocities(y.data())(0, i) = 0.3 * t / 2.0;
        L.temperatures(y.data())[i] = 0.2 + 0.4 * t / 3.0;
    }
    const testing::EnergyRates rates = testing::energy_rates(model, t, y);
    EXPECT_GT(std::abs(rates.flows.external_work), 0.0);
    EXPECT_NEAR(rates.along_flow, rates.of_flows, 1e-6 * (std::abs(rates.along_flow) + 1.0))
        << "dH/dt " << rates.along_flow << " flows " << rates.of_flows;
}

class RigidRun : public ::testing::TestWithParam<Method> {};

TEST_P(RigidRun, EnergyBudgetClosesAndMembersMoveAsOne) {
    // H(t) - H(0) = reservoir heat + holder's work + the loads' and gravity's work, through the
    // ramps and the table's kink, while the slider slides on x and both bodies move on y.
    const System system = testing::loaded_system(2);
    const ModelOptions options = rigid_options(HeatClosure::Consistent);
    Simulation sim(system, options, tight(GetParam()));
    const double h0 = sim.energy().total();
    sim.advance_to(2.2);  // past the table's kink and the velocity ramp's end, mid temperature ramp
    const EnergyFlows flows = sim.flows();
    const double change = sim.energy().total() - h0;
    const Matrix x = sim.positions(), v = sim.velocities();
    double spread = 0.0, travel = 0.0;
    for (const char* name : {"bottom", "top"}) {
        const std::vector<int>& members = system.group(name).members;
        const int first = members.front();
        travel = std::max(travel, std::abs(x(1, first) - system.positions()(1, first)));
        for (int i : members) {
            spread = std::max(spread, std::abs(v(1, i) - v(1, first)));
            const double moved = x(1, i) - system.positions()(1, i), leader_moved = x(1, first) - system.positions()(1, first);
            spread = std::max(spread, std::abs(moved - leader_moved));
        }
    }
    std::printf("H change %.6e, supplied %.6e (external %.4e); rigid spread %.2e over a travel of %.3e\n", change,
                flows.supplied(), flows.external_work, spread, travel);
    EXPECT_GT(travel, 1e-3);
    EXPECT_LT(spread, 1e-7);
    EXPECT_GT(std::abs(flows.external_work), 1e-3);
    EXPECT_NEAR(change, flows.supplied(), 1e-5 * (std::abs(flows.reservoir_heat) + std::abs(flows.prescribed_work) +
                                                  std::abs(flows.external_work)));
}

INSTANTIATE_TEST_SUITE_P(Rigid, RigidRun, ::testing::Values(Method::CvodeBdf, Method::ArkodeImex),
                         [](const auto& info) { return to_string(info.param) == "cvode-bdf" ? "CvodeBdf" : "ArkodeImex"; });

INSTANTIATE_TEST_SUITE_P(Rigid, RigidModel,
                         ::testing::Values(RigidCase{2, HeatClosure::Consistent}, RigidCase{2, HeatClosure::Paper},
                                           RigidCase{3, HeatClosure::Consistent}),
                         [](const auto& info) {
                             return std::to_string(info.param.dim) + "D" +
                                    (info.param.closure == HeatClosure::Consistent ? "Consistent" : "Paper");
                         });


struct Solver {
    Method method;
    LinearSolver linear;
    const char* name;
};

class FreeBlock : public ::testing::TestWithParam<Solver> {};

TEST_P(FreeBlock, AcceleratesAsTotalForceOverTotalMass) {
    // A block of viscous, conducting, unevenly heavy particles started with different velocities,
    // pushed by f on each of its n particles: it starts at its mean velocity V0 and, its internal
    // forces summing to zero, every member moves by V0 t + (n f / M) t^2 / 2. The applied force's
    // work n f . dX is its kinetic energy gained: the energy budget closes.
    System system = testing::disordered_crystal(testing::small_spec(2, 3, false), 0.05, 5, 0.2, 0.7, 0.4);
    for (int i = 0; i < system.size(); ++i) system.masses()[i] = 1.0 + 0.25 * (i % 4);
    std::vector<int> all(std::size_t(system.size()));
    for (int i = 0; i < system.size(); ++i) all[std::size_t(i)] = i;
    system.add_group("block", all);
    ModelOptions options = testing::viscous_conducting_options();
    GroupCondition block;
    block.group = "block";
    block.rigid = true;
    block.force = Vec3(0.02, -0.05, 0.0);
    options.conditions = {block};
    const double mass = system.masses().sum();
    const Eigen::Vector2d momentum = system.velocities() * system.masses();
    const Vec3 V0 = Vec3(momentum.x(), momentum.y(), 0.0) / mass;
    ASSERT_GT(system.velocities().rowwise().maxCoeff().x() - system.velocities().rowwise().minCoeff().x(), 0.1);
    const Vec3 a = double(system.size()) * block.force / mass;

    Simulation sim(system, options, tight(GetParam().method, GetParam().linear));
    const double h0 = sim.energy().total();
    const double t = 3.0;
    sim.advance_to(t);
    const Matrix x = sim.positions(), v = sim.velocities();
    const Vec3 moved = V0 * t + 0.5 * a * t * t;
    const double tolerance = GetParam().method == Method::ArkodeErk ? 1e-9 : 2e-6;
    double spread = 0.0;
    for (int i = 0; i < system.size(); ++i)
        for (int axis = 0; axis < 2; ++axis) {
            EXPECT_NEAR(x(axis, i) - system.positions()(axis, i), moved[axis], tolerance) << i;
            EXPECT_NEAR(v(axis, i), V0[axis] + a[axis] * t, tolerance) << i;
            spread = std::max(spread, std::abs(v(axis, i) - v(axis, 0)));
        }
    std::printf("%s: displacement error %.2e, member velocity spread %.2e, steps %lld\n", GetParam().name,
                std::abs(x(1, 0) - system.positions()(1, 0) - moved[1]), spread,
                static_cast<long long>(sim.stats().steps));
    EXPECT_LT(spread, 1e-9);
    const double work = double(system.size()) * block.force.head(2).dot(moved.head(2));
    EXPECT_NEAR(sim.flows().external_work, work, 1e-6 * std::abs(work));
    EXPECT_NEAR(sim.energy().total() - h0, sim.flows().supplied(), 1e-6 * std::abs(work));
}

INSTANTIATE_TEST_SUITE_P(Rigid, FreeBlock,
                         ::testing::Values(Solver{Method::ArkodeErk, LinearSolver::Automatic, "ArkodeErk"},
                                           Solver{Method::CvodeBdf, LinearSolver::Gmres, "CvodeBdfGmres"},
                                           Solver{Method::CvodeBdf, LinearSolver::Klu, "CvodeBdfKlu"}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Rigid, PistonOnAHarmonicWallOscillatesAboutItsBalance) {
    // Two rows of three: only the lower row reaches the wall (U = eps (h - c)^2 for h < c), so it
    // carries the whole load n f of both. The body balances at n_low 2 eps (c - h*) = -n f_y
    // and, undamped, oscillates about h* at omega^2 = 2 eps n_low / M. Without the rigid
    // coupling the upper row would fall freely.
    Box box;
    box.dim = 2;
    box.lo = Vec3(0, 0, 0);
    box.hi = Vec3(6, 6, 0);
    box.boundary = {Boundary::Free, Boundary::Free, Boundary::Free};
    const double h0 = 1.4;
    Matrix x(2, 6);
    x << 1.5, 2.5, 3.5, 1.5, 2.5, 3.5, h0, h0, h0, h0 + 1.0, h0 + 1.0, h0 + 1.0;
    System system(box, x);
    system.add_group("piston", std::vector<int>{0, 1, 2, 3, 4, 5});
    ModelOptions options;
    WallParams wall;
    wall.point = Vec3::Zero();
    wall.normal = Vec3(0, 1, 0);
    wall.potential = WallPotential::Harmonic;
    wall.strength = 2.0;
    wall.cutoff = 1.5;
    options.walls = {wall};
    GroupCondition piston;
    piston.group = "piston";
    piston.rigid = true;
    piston.force = Vec3(0.0, -0.5, 0.0);
    options.conditions = {piston};
    const double mass = 6.0, stiffness = 3 * 2.0 * wall.strength;
    const double balance = wall.cutoff - 6 * 0.5 / stiffness;  // 1.25: the lower row stays in range
    const double omega = std::sqrt(stiffness / mass);
    Simulation sim(system, options, tight(Method::CvodeBdf));
    for (const double t : {1.0, 2.5, 4.0}) {
        sim.advance_to(t);
        const double expected = balance + (h0 - balance) * std::cos(omega * t);
        for (int i = 0; i < 6; ++i) {
            EXPECT_NEAR(sim.positions()(1, i) - (i < 3 ? 0.0 : 1.0), expected, 1e-6) << "t " << t << " particle " << i;
            EXPECT_NEAR(sim.positions()(0, i), x(0, i), 1e-9);  // the internal forces cancel on x too
        }
    }
}

// A crystal column on a clamped base, periodic across, its top row a rigid piston pushed down by
// f_y on each of its n particles; viscous, so it comes to rest.
struct Column {
    System system;
    ModelOptions options;
};

Column column_under_piston(double f_y) {
    LatticeSpec spec = testing::small_spec(2, 5, true);
    spec.cells[1] = 3;
    spec.boundary[1] = Boundary::Free;
    Column c{System::from_lattice(spec), testing::viscous_conducting_options()};
    const double top = c.system.positions().row(1).maxCoeff(), bottom = c.system.positions().row(1).minCoeff();
    Region base, lid;
    base.hi[1] = bottom + 0.5;
    lid.lo[1] = top - 0.5;
    c.system.add_group("base", base);
    c.system.add_group("piston", lid);
    GroupCondition clamp;
    clamp.group = "base";
    clamp.hold_velocity = true;
    GroupCondition piston;
    piston.group = "piston";
    piston.rigid = true;
    piston.rigid_axes = {{false, true, false}};
    piston.force = Vec3(0.0, f_y, 0.0);
    c.options.conditions = {clamp, piston};
    c.options.dissipation.eta = c.options.dissipation.zeta = 3.0;  // settles within t = 30
    return c;
}

struct Settled {
    double height = 0.0;     // the piston's mean y
    double speed = 0.0;      // its largest |v_y|
    double imbalance = 0.0;  // |sum of the forces on its members, y| (applied included)
    double load = 0.0;       // |n f_y|
};

Settled settle(double f_y, LinearSolver solver, double t_end) {
    const Column c = column_under_piston(f_y);
    IntegratorOptions o = tight(Method::CvodeBdf, solver);
    o.rtol = 1e-7;
    Simulation sim(c.system, c.options, o);
    sim.advance_to(t_end);
    const std::vector<int>& piston = c.system.group("piston").members;
    Model model(c.system, c.options);
    const Matrix forces = model.total_forces(sim.state(), t_end);
    Settled s;
    for (int i : piston) {
        s.height += sim.positions()(1, i) / double(piston.size());
        s.speed = std::max(s.speed, std::abs(sim.velocities()(1, i)));
        s.imbalance += forces(1, i);
    }
    s.imbalance = std::abs(s.imbalance);
    s.load = std::abs(f_y) * double(piston.size());
    std::printf("f_y %.3f (%s): piston height %.6f, speed %.2e, force imbalance %.2e of load %.3f, steps %lld\n", f_y,
                solver == LinearSolver::Klu ? "klu" : "gmres", s.height, s.speed, s.imbalance, s.load,
                static_cast<long long>(sim.stats().steps));
    return s;
}

TEST(Rigid, PistonOnACrystalColumnSettlesWhereTheColumnCarriesItsLoad) {
    // At rest the column's push on the piston balances the load: the sum of the forces on its
    // members (applied included) vanishes. The compression beyond the unloaded column's is
    // linear in a small load: twice the load, twice the compression.
    const double t_end = 30.0;
    const Settled free = settle(0.0, LinearSolver::Gmres, t_end);
    const Settled once = settle(-0.05, LinearSolver::Gmres, t_end);
    const Settled twice = settle(-0.10, LinearSolver::Klu, t_end);
    for (const Settled* s : {&once, &twice}) {
        EXPECT_LT(s->speed, 1e-8);
        EXPECT_LT(s->imbalance, 1e-8 * s->load);
    }
    const double first = free.height - once.height, second = free.height - twice.height;
    EXPECT_GT(first, 1e-3);
    EXPECT_NEAR(second / first, 2.0, 0.05);  // measured 1.99
}

TEST(Rigid, GroupObservablesOfAFreeBlockAreItsLoadAndTheLoadsWork) {
    // A crystal given thermal velocities, made one rigid body pushed by f on each of its 40
    // particles: it starts at its mean velocity (all the kinetic energy is the body's), the sum
    // of its forces is n f (the internal ones cancel), and the work of those forces, the group's
    // `work`, is the applied force's work (external_work) and the kinetic energy gained.
    Case c = parse_case(R"(
[system]
lattice = "hex"
cells = [5, 4]
spacing = 1.0
boundary = ["periodic", "free"]
temperature = 0.05
thermal_velocity = {temperature = 0.2, seed = 3}
[dissipation]
eta = 0.5
zeta = 0.5
[[group]]
name = "block"
rigid = true
force = [0.01, -0.02]
[integrator]
method = "cvode-bdf"
rtol = 1e-9
[run]
t_end = 2.0
output_interval = 0.5
)",
                        "rigid-block.toml");
    c.run.output = (testing::process_scratch("rigid-") / "block.h5").string();
    c.run.checkpoint.clear();
    Simulation sim(build_system(c), c.model, c.integrator);
    run_simulation(sim, c.run, c.run_text);
    const H5mdReader reader(c.run.output);
    const std::vector<double> kinetic = reader.observable("kinetic_energy").values;
    const std::vector<double> work = reader.observable("block.work").values;
    const std::vector<double> external = reader.observable("external_work").values;
    const std::vector<double> force_y = reader.observable("block.force_y").values;
    ASSERT_EQ(work.size(), 5u);
    EXPECT_GT(kinetic.back() - kinetic.front(), 1e-3);
    for (std::size_t k = 0; k < work.size(); ++k) {
        EXPECT_NEAR(work[k], kinetic[k] - kinetic.front(), 1e-7) << "frame " << k;
        EXPECT_NEAR(work[k], external[k], 1e-7) << "frame " << k;
        EXPECT_NEAR(force_y[k], -0.02 * 40, 1e-9) << "frame " << k;
    }
}

TEST(Rigid, OverlappingRigidGroupsAndHeldRigidAxesAreRejected) {
    System system = testing::disordered_crystal(testing::small_spec(2, 5, true), 0.05, 5);
    Region low;
    low.hi[1] = system.box().lo[1] + 1.5;
    system.add_group("low", low);
    system.add_group("all", Region{});
    GroupCondition a;
    a.group = "low";
    a.rigid = true;
    GroupCondition b = a;
    b.group = "all";
    ModelOptions options;
    options.conditions = {a, b};
    try {
        Model model(system, options);
        ADD_FAILURE() << "two rigid groups sharing particles were accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("group 'all': particle"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("also in rigid group 'low'"), std::string::npos) << e.what();
    }
    GroupCondition clamp;
    clamp.group = "all";
    clamp.hold_velocity = true;
    clamp.hold_axes = {{false, true, false}};
    options.conditions = {a, clamp};
    try {
        Model model(system, options);
        ADD_FAILURE() << "a rigid axis held by another group was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("group 'low': group 'all' holds the velocity"), std::string::npos)
            << e.what();
    }
    // An empty rigid group is no body (a distributed model's range probe has empty groups).
    Region nowhere;
    nowhere.lo[0] = system.box().hi[0] + 1.0;
    system.add_group("nowhere", nowhere);
    GroupCondition empty = a;
    empty.group = "nowhere";
    options.conditions = {empty};
    EXPECT_NO_THROW(Model(system, options));
    // Held by its own hold_axes on every axis: nothing is rigid.
    GroupCondition held = a;
    held.hold_velocity = true;
    options.conditions = {held};
    EXPECT_THROW(options.validate(), Error);
}

const char* const rigid_case = R"(
[system]
cells = [6, 4]

[[group]]
name = "slider"
region = {hi = [inf, 1.0]}
velocity = [0.1, 0.0]
hold_axes = ["x"]
rigid = true
force = [0.0, -0.3]

[[group]]
name = "piston"
region = {lo = [-inf, 3.0]}
rigid = true
rigid_axes = ["y"]
force_ramp = {from = [0.0, 0.0], time = 1.5}
force = [0.0, -0.1]
)";

TEST(RigidKeys, CaseKeysReadAndResolveBackToTheSameGroups) {
    const Case c = parse_case(rigid_case, "rigid.toml");
    ASSERT_EQ(c.model.conditions.size(), 2u);
    const GroupCondition& slider = c.model.conditions[0];
    EXPECT_TRUE(slider.rigid);
    EXPECT_FALSE(slider.rigid_on(0));  // held there
    EXPECT_TRUE(slider.rigid_on(1));
    const GroupCondition& piston = c.model.conditions[1];
    EXPECT_TRUE(piston.rigid);
    EXPECT_FALSE(piston.rigid_on(0));
    EXPECT_TRUE(piston.rigid_on(1));
    // The slider's rigid axes are its default (every axis not held): not written back.
    EXPECT_NE(c.run_text.find("rigid_axes = [\"y\"]"), std::string::npos) << c.run_text;
    EXPECT_EQ(c.run_text.find("rigid_axes"), c.run_text.rfind("rigid_axes")) << c.run_text;
    const Case again = parse_case(c.run_text, "resolved.toml");
    ASSERT_EQ(again.model.conditions.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k)
        for (int axis = 0; axis < 2; ++axis)
            EXPECT_EQ(again.model.conditions[k].rigid_on(axis), c.model.conditions[k].rigid_on(axis));
    EXPECT_EQ(again.run_text, c.run_text);
    const Case plain =
        parse_case("[system]\ncells = [6, 4]\n[[group]]\nname = \"g\"\nforce = [0.0, -0.1]\n", "plain.toml");
    EXPECT_FALSE(plain.model.conditions[0].rigid);
    EXPECT_EQ(plain.run_text.find("rigid"), std::string::npos) << plain.run_text;
}

}  // namespace
}  // namespace mesotherm
