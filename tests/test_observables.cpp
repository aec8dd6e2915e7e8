// Observables written with every frame (mesotherm/observables.hpp) against physics: a held wall
// carries the load pressing on it, a reservoir's heat is what the rest of a closed system gained,
// a rigidly sliding crystal carries rho v A t through a plane, and the molten fraction follows the
// model's own alpha(T). Also the strictness of `run.observables` in case files.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/checkpoint.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/run.hpp"
#include "mesotherm/simulation.hpp"
#include "support/test_files.hpp"

namespace mesotherm {
namespace {

namespace fs = std::filesystem;
using Series = std::map<std::string, H5mdObservable>;

/// Runs the case @p text (output in this process's scratch directory as @p stem.h5) and reads
/// back every observable.
Series run_case(const std::string& text, const std::string& stem) {
    Case c = parse_case(text, stem + ".toml");
    c.run.output = (testing::process_scratch("observables-") / (stem + ".h5")).string();
    c.run.checkpoint.clear();
    Simulation sim(build_system(c), c.model, c.integrator);
    run_simulation(sim, c.run, c.run_text);
    const H5mdReader reader(c.run.output);
    Series series;
    for (const std::string& name : reader.observable_names()) series[name] = reader.observable(name);
    return series;
}

double last(const Series& series, const std::string& name) {
    const auto found = series.find(name);
    if (found == series.end()) throw Error("no observable " + name);
    return found->second.values.back();
}

// 40 particles, 8 rows of 5 along the periodic x axis (edge 5), free along y.
const std::string crystal = R"(
[system]
lattice = "hex"
cells = [5, 4]
spacing = 1.0
boundary = ["periodic", "free"]
temperature = 0.05
)";

// A block pushed down (0.2 on each of the 5 particles of its top row) onto a wall held at rest:
// once the viscous block has settled, the force the wall feels is the load, and the holder's
// reaction its opposite; the top row, its load included, feels nothing.
TEST(Observables, HeldWallCarriesTheLoadAtSteadyState) {
    const Series s = run_case(crystal + R"(
[potential]
mixing = "constant"
alpha = 1.0
[dissipation]
eta = 2.0
zeta = 2.0
[[group]]
name = "wall"
region = {hi = [inf, 0.5]}
velocity = [0.0, 0.0]
[[group]]
name = "top"
region = {lo = [-inf, 5.5]}
force = [0.0, -0.2]
[integrator]
method = "cvode-bdf"
rtol = 1e-8
[run]
t_end = 60.0
output_interval = 20.0
)",
                              "held-wall");
    const double load = 5 * -0.2;
    EXPECT_EQ(last(s, "wall.count"), 5.0);
    EXPECT_EQ(last(s, "top.count"), 5.0);
    EXPECT_NEAR(last(s, "wall.force_y"), load, 1e-6 * std::abs(load));  // -1.00000000 at t = 60
    EXPECT_NEAR(last(s, "wall.force_x"), 0.0, 1e-9);
    EXPECT_NEAR(last(s, "top.force_y"), 0.0, 1e-6 * std::abs(load));
    EXPECT_EQ(last(s, "wall.work"), 0.0);  // held at rest: its force does no work
    EXPECT_EQ(last(s, "wall.mean_velocity_y"), 0.0);
    // Early on the block is still falling: the wall does not carry the load yet.
    EXPECT_GT(std::abs(s.at("wall.force_y").values.front() - load), 0.1);
}

// Every particle held at rest, the bottom rows a reservoir at 0.5, the rest at 0.05 conducting:
// the only energy that moves is heat, so the rest's thermal energy rises by what the reservoir
// gives, -heat (its own thermal energy is fixed).
TEST(Observables, ReservoirHeatIsTheRestsThermalEnergyGain) {
    const Series s = run_case(crystal + R"(
[potential]
mixing = "constant"
alpha = 1.0
[heat]
conductivity = 0.5
[[group]]
name = "frozen"
velocity = [0.0, 0.0]
[[group]]
name = "hot"
region = {hi = [inf, 1.0]}
temperature = 0.5
[integrator]
method = "cvode-bdf"
rtol = 1e-9
[run]
t_end = 4.0
output_interval = 1.0
)",
                              "reservoir");
    const std::vector<double>& thermal = s.at("thermal_energy").values;
    const double gained = thermal.back() - thermal.front();
    EXPECT_GT(gained, 0.5);  // a real flow, not a rounding error
    // The trapezoidal rule over the accepted steps, as the energy flows: 4.5e-5 of the gain at
    // rtol 1e-9 (summing the 5 frame samples instead would miss by about 10%).
    EXPECT_NEAR(-last(s, "hot.heat"), gained, 1e-4 * gained);
    EXPECT_NEAR(last(s, "hot.heat"), -last(s, "reservoir_heat"), 1e-12 * gained);
    EXPECT_NEAR(last(s, "frozen.heat"), 0.0, 1e-9 * gained);  // conduction moves heat, creates none
    EXPECT_EQ(last(s, "hot.mean_temperature"), 0.5);
}

// A warm, free crystal with dissipation: the work of the forces on the group of every particle is
// its kinetic energy change, with a stiff solver and with Verlet (whose flows are accounted at
// its evaluated state: the group integrals follow the same rule, with no evaluation of their own).
class FreeGroupWork : public ::testing::TestWithParam<std::string> {};

TEST_P(FreeGroupWork, IsTheKineticEnergyChange) {
    const std::string integrator = GetParam() == "verlet" ? "method = \"verlet\"\ndt = 0.002\n"
                                                          : "method = \"cvode-bdf\"\nrtol = 1e-9\n";
    const Series s = run_case(crystal + R"(thermal_velocity = {temperature = 0.2, seed = 3}
[potential]
mixing = "constant"
alpha = 1.0
[dissipation]
eta = 0.5
zeta = 0.5
[[group]]
name = "all"
[integrator]
)" + integrator + R"(
[run]
t_end = 2.0
output_interval = 0.5
)",
                              "free-work-" + GetParam());
    const std::vector<double>& kinetic = s.at("kinetic_energy").values;
    const std::vector<double>& work = s.at("all.work").values;
    const double scale = kinetic.front();
    EXPECT_GT(std::abs(kinetic.back() - kinetic.front()), 0.1 * scale);  // the forces did real work
    // They differ by the integration error of the state (1.6e-4 of the initial kinetic energy
    // for both, as H drifts; for Verlet it falls as dt^2: 4e-5 at dt = 0.001).
    for (std::size_t k = 0; k < work.size(); ++k)
        EXPECT_NEAR(work[k], kinetic[k] - kinetic.front(), 3e-4 * scale) << "frame " << k;
    EXPECT_NEAR(last(s, "all.force_x"), 0.0, 1e-10);  // internal forces cancel
}

INSTANTIATE_TEST_SUITE_P(Integrators, FreeGroupWork, ::testing::Values("cvode-bdf", "verlet"),
                         [](const auto& info) { return info.param == "verlet" ? "Verlet" : "CvodeBdf"; });

// The whole crystal slides at v = 0.25 along the periodic x axis: through a plane across it pass
// rho v A t = (N m / L) v t particles' mass, exactly (16 at t = 8; 48 at t = 24, once vt exceeds
// the box edge 5, through the plane and its periodic images); none through a plane along x.
TEST(Observables, SlidingCrystalCarriesRhoVATThroughAPlane) {
    const Series s = run_case(crystal + R"(
[potential]
mixing = "constant"
alpha = 1.0
[[group]]
name = "all"
velocity = [0.25, 0.0]
[integrator]
method = "cvode-bdf"
rtol = 1e-8
[run]
t_end = 24.0
output_interval = 8.0
observables = [{name = "across", kind = "mass_flux", axis = "x", at = 2.3},
               {name = "along", kind = "mass_flux", axis = "y", at = 2.0}]
)",
                              "sliding");
    const H5mdObservable& across = s.at("across");
    ASSERT_EQ(across.values.size(), 4u);
    for (std::size_t k = 0; k < across.values.size(); ++k)
        EXPECT_EQ(across.values[k], 40.0 / 5.0 * 0.25 * across.times[k]) << "t = " << across.times[k];
    EXPECT_EQ(last(s, "along"), 0.0);
    EXPECT_DOUBLE_EQ(last(s, "all.mean_velocity_x"), 0.25);
}

// The bottom rows held at 0.9, the rest at 0.05, nothing moving: with Tm = 0.45 the hot rows are
// molten and the cold ones not; with Tm = 1.2 nothing is (the model's alpha, not a fixed Tm).
TEST(Observables, MoltenFractionFollowsTheModelsPairWeight) {
    const auto text = [](double melting) {
        return crystal + R"(
[potential]
mixing = "first-order"
Tm = )" + std::to_string(melting) +
               R"(
width = 0.05
[[group]]
name = "frozen"
velocity = [0.0, 0.0]
[[group]]
name = "hot"
region = {hi = [inf, 1.0]}
temperature = 0.9
[run]
t_end = 0.1
output_interval = 0.1
observables = [{name = "hot_rows", kind = "molten_fraction", region = {hi = [inf, 1.0]}},
               {name = "cold_rows", kind = "molten_fraction", region = {lo = [-inf, 1.0]}},
               {name = "everything", kind = "molten_fraction"}]
)";
    };
    const Series low = run_case(text(0.45), "molten-low");
    EXPECT_EQ(last(low, "hot_rows"), 1.0);
    EXPECT_EQ(last(low, "cold_rows"), 0.0);
    EXPECT_EQ(last(low, "everything"), last(low, "hot.count") / 40.0);
    EXPECT_GT(last(low, "hot.count"), 0.0);
    const Series high = run_case(text(1.2), "molten-high");
    EXPECT_EQ(last(high, "hot_rows"), 0.0);
    EXPECT_EQ(last(high, "everything"), 0.0);
}

// A run to t = 4 in one go, and the same run stopped at t = 2 and continued from its checkpoint:
// the continued run's work, heat and mass flux carry on from the checkpoint's totals.
TEST(Observables, RestartContinuesTheCumulativeOnes) {
    const std::string text = crystal + R"(thermal_velocity = {temperature = 0.2, seed = 5}
[potential]
mixing = "constant"
alpha = 1.0
[dissipation]
eta = 1.0
zeta = 1.0
[heat]
conductivity = 0.5
[[group]]
name = "floor"
region = {hi = [inf, 0.5]}
velocity = [0.1, 0.0]
temperature = 0.3
[integrator]
method = "cvode-bdf"
rtol = 1e-8
[run]
t_end = 4.0
output_interval = 1.0
observables = [{name = "across", kind = "mass_flux", axis = "x", at = 2.1}]
)";
    const Series whole = run_case(text, "restart-whole");
    Case c = parse_case(text, "restart.toml");
    const fs::path dir = testing::process_scratch("observables-");
    c.run.output = (dir / "restart-first.h5").string();
    c.run.checkpoint = (dir / "restart-first.checkpoint.h5").string();
    c.run.t_end = 2.0;
    Simulation first(build_system(c), c.model, c.integrator);
    run_simulation(first, c.run, c.run_text);
    const CheckpointData data = read_checkpoint(c.run.checkpoint);
    const std::map<std::string, double> totals = observables_from_checkpoint(data);
    EXPECT_EQ(totals.size(), 3u);  // floor.work, floor.heat, across
    Simulation second(build_system(c), c.model, c.integrator, data.time);
    StateLayout layout = second.layout();
    Vector y(layout.size());
    layout.positions(y.data()) = data.x;
    layout.velocities(y.data()) = data.v;
    layout.temperatures(y.data()) = data.T;
    second.restart(data.time, y.data(), flows_from_checkpoint(data));
    c.run.output = (dir / "restart-second.h5").string();
    c.run.checkpoint = (dir / "restart-second.checkpoint.h5").string();
    c.run.t_end = 4.0;
    RunContinuation continuation;
    continuation.first_step = data.step;
    continuation.observables = totals;
    run_simulation(second, c.run, c.run_text, {}, continuation);
    const H5mdReader reader(c.run.output);
    for (const char* name : {"floor.work", "floor.heat", "across"}) {
        const double expected = last(whole, name);
        EXPECT_GT(std::abs(totals.at(name)), 1e-3) << name << " had accumulated something by t = 2";
        // The continued run restarts the integrator (its steps differ): the integrals agree to its tolerance.
        EXPECT_NEAR(reader.observable(name).values.back(), expected, 1e-5 * std::max(1.0, std::abs(expected))) << name;
    }
}

// A run that fails (its step limit) checkpoints its last good state with the cumulative
// observables as of that step, so that a restart from it continues them too.
TEST(Observables, CheckpointAfterAFailureKeepsTheCumulativeOnes) {
    Case c = parse_case(crystal + R"(thermal_velocity = {temperature = 0.2, seed = 5}
[potential]
mixing = "constant"
alpha = 1.0
[[group]]
name = "floor"
region = {hi = [inf, 0.5]}
velocity = [0.5, 0.0]
[integrator]
method = "cvode-bdf"
max_steps = 40
[run]
t_end = 50.0
output_interval = 50.0
observables = [{name = "across", kind = "mass_flux", axis = "x", at = 2.01}]
)",
                        "failing.toml");
    const fs::path dir = testing::process_scratch("observables-");
    c.run.output = (dir / "failing.h5").string();
    c.run.checkpoint = (dir / "failing.checkpoint.h5").string();
    Simulation sim(build_system(c), c.model, c.integrator);
    EXPECT_THROW(run_simulation(sim, c.run, c.run_text), Error);
    const CheckpointData data = read_checkpoint(c.run.checkpoint);
    const std::map<std::string, double> totals = observables_from_checkpoint(data);
    ASSERT_EQ(totals.size(), 3u);
    EXPECT_GT(data.time, 0.02);  // the floor row, sliding at 0.5, has carried its particle at x = 2 past 2.01
    EXPECT_NE(totals.at("floor.work"), 0.0);
    EXPECT_GE(totals.at("across"), 1.0) << "t = " << data.time;
}

void expect_case_error(const std::string& observables, const std::string& expected) {
    const std::string text = crystal + "[[group]]\nname = \"wall\"\nregion = {hi = [inf, 0.5]}\n[run]\nobservables = " +
                             observables + "\n";
    try {
        parse_case(text, "bad.toml");
        ADD_FAILURE() << "accepted: " << observables;
    } catch (const Error& error) {
        const std::string what = error.what();
        EXPECT_NE(what.find(expected), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}

TEST(Observables, CaseKeysAreStrict) {
    expect_case_error(R"([{name = "f", kind = "mass_flux", axis = "z", at = 1.0}])",
                      "run.observables[1].axis: 'z' is not an axis of this 2D case");
    expect_case_error(R"([{name = "f", kind = "mass_flux", axis = "x"}])", "run.observables[1].at: a mass_flux needs");
    expect_case_error(R"([{name = "f", kind = "molten_fraction", at = 1.0}])",
                      "run.observables[1].at: only applies to kind = \"mass_flux\"");
    expect_case_error(R"([{name = "f", kind = "mass_flux", axis = "x", at = 1.0, region = {}}])",
                      "run.observables[1].region: only applies");
    expect_case_error(R"([{name = "wall", kind = "molten_fraction"}])", "run.observables[1].name: 'wall' is a group's name");
    expect_case_error(R"([{name = "total_energy", kind = "molten_fraction"}])", "every run writes");
    expect_case_error(R"([{name = "a.b", kind = "molten_fraction"}])", "may not contain '.'");
    expect_case_error(R"([{name = "f", kind = "molten_fraction"}, {name = "f", kind = "molten_fraction"}])",
                      "run.observables[2].name: observable 'f' is defined twice");
    expect_case_error(R"([{name = "f", kind = "flux"}])", "run.observables[1].kind:");
    expect_case_error(R"([{name = "f", kind = "molten_fraction", colour = 1}])", "run.observables[1].colour: unknown key");
    expect_case_error(R"([{kind = "molten_fraction"}])", "run.observables[1].name: every observable needs a name");
}

TEST(Observables, ResolvedCaseKeepsThem) {
    const Case c = parse_case(crystal + "[run]\nobservables = [{name = \"f\", kind = \"mass_flux\", axis = \"y\", at = 1.5}, "
                                        "{name = \"m\", kind = \"molten_fraction\", region = {lo = [1.0]}}]\n",
                              "ok.toml");
    const Case again = parse_case(c.run_text, "again.toml");
    ASSERT_EQ(again.run.observables.size(), 2u);
    EXPECT_EQ(again.run.observables[0].axis, 1);
    EXPECT_EQ(again.run.observables[0].at, 1.5);
    EXPECT_EQ(again.run.observables[1].kind, ObservableKind::MoltenFraction);
    EXPECT_EQ(again.run.observables[1].region.lo[0], 1.0);
    EXPECT_EQ(again.run_text, c.run_text);
}

}  // namespace
}  // namespace mesotherm
