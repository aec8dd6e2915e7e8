// Comparing integrators: method specs, errors against the reference, failure reporting, CSV
// output and the reference cache.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "mesotherm/compare.hpp"
#include "mesotherm/error.hpp"
#include "support/configurations.hpp"

namespace mesotherm {
namespace {

System small_crystal() {
    // 30 particles in a periodic 2D hex crystal, warm, moving and slightly disordered.
    LatticeSpec spec = testing::small_spec(2, 5, true);
    spec.cells = {5, 3, 1};
    return testing::disordered_crystal(spec, 0.05, 5, 0.2, 0.2, 0.3);
}

ModelOptions dissipative_model() {
    ModelOptions o;
    o.potential.pair_cutoff = 1.8;
    o.potential.kernel_radius = 1.8;
    o.potential.alpha = 0.5;
    o.dissipation_enabled = true;
    o.dissipation.eta = o.dissipation.zeta = 0.5;
    o.dissipation.radius = 1.8;
    o.heat.conductivity = 0.5;
    o.heat.radius = 1.6;
    return o;
}

IntegratorOptions base_options() {
    IntegratorOptions o;
    o.rtol = 1e-6;
    o.atol_position = o.atol_velocity = o.atol_temperature = 1e-8;
    return o;
}

std::string temp_path(const std::string& name) {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    return (std::filesystem::temp_directory_path() /
            ("mesotherm-compare-" + std::to_string(::getpid()) + "-" + test->name() + "-" + name))
        .string();
}

constexpr double kEnd = 0.5;

TEST(MethodSpec, ParsesMethodSolverAndStepInAnyOrder) {
    MethodSpec s = parse_method_spec("cvode-bdf");
    EXPECT_EQ(s.method, Method::CvodeBdf);
    EXPECT_EQ(s.linear_solver, LinearSolver::Automatic);
    EXPECT_EQ(s.dt, 0.0);
    EXPECT_FALSE(s.fixed_step());

    s = parse_method_spec("cvode-bdf:klu");
    EXPECT_EQ(s.linear_solver, LinearSolver::Klu);
    s = parse_method_spec("arkode-imex:gmres");
    EXPECT_EQ(s.method, Method::ArkodeImex);
    EXPECT_EQ(s.linear_solver, LinearSolver::Gmres);
    s = parse_method_spec("verlet:dt=1e-3");
    EXPECT_EQ(s.method, Method::Verlet);
    EXPECT_DOUBLE_EQ(s.dt, 1e-3);
    EXPECT_TRUE(s.fixed_step());
    s = parse_method_spec("arkode-erk");
    EXPECT_EQ(s.method, Method::ArkodeErk);
    s = parse_method_spec(" arkode-dirk:dt=0.01:dense ");
    EXPECT_EQ(s.text, "arkode-dirk:dt=0.01:dense");
    EXPECT_EQ(s.linear_solver, LinearSolver::Dense);
    EXPECT_DOUBLE_EQ(s.dt, 0.01);
    EXPECT_TRUE(s.fixed_step());
}

TEST(MethodSpec, RejectsBadSpecsNamingThem) {
    for (const std::string bad :
         {"", "bdf", "cvode-bdf:", "cvode-bdf:lu", "verlet:dt=abc", "verlet:dt=-1", "verlet:dt=0", "verlet:dt=1e-3x",
          "verlet:dt=inf", "cvode-bdf:dt=0.1", "arkode-erk:klu", "verlet:dense:dt=1", "cvode-bdf:klu:dense",
          "verlet:dt=1:dt=2", "cvode-bdf,arkode-erk"}) {
        try {
            parse_method_spec(bad);
            ADD_FAILURE() << "accepted '" << bad << "'";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("method spec '" + bad), std::string::npos) << e.what();
        }
    }
}

TEST(MethodSpec, VerletTakesItsStepFromTheSpecOrTheBase) {
    IntegratorOptions base = base_options();
    EXPECT_THROW(apply_method_spec(parse_method_spec("verlet"), base), Error);
    base.dt = 2e-3;
    EXPECT_DOUBLE_EQ(apply_method_spec(parse_method_spec("verlet"), base).dt, 2e-3);
    EXPECT_DOUBLE_EQ(apply_method_spec(parse_method_spec("verlet:dt=1e-3"), base).dt, 1e-3);
    const IntegratorOptions bdf = apply_method_spec(parse_method_spec("cvode-bdf:klu"), base);
    EXPECT_EQ(bdf.dt, 0.0);  // a base step for verlet does not leak into cvode
    EXPECT_EQ(bdf.linear_solver, LinearSolver::Klu);
    EXPECT_EQ(bdf.rtol, base.rtol);
}

TEST(Compare, ErrorsShrinkAsToleranceTightensAndTheReferenceMatchesItself) {
    const std::vector<double> rtols = {1e-3, 1e-5, 1e-7, 1e-10};
    const ComparisonResult result =
        compare_integrators(small_crystal(), dissipative_model(), base_options(), kEnd, {"cvode-bdf"}, rtols);
    ASSERT_EQ(result.runs.size(), rtols.size());
    EXPECT_EQ(result.reference_computations, 1);
    EXPECT_FALSE(result.reference_from_cache);
    EXPECT_GT(result.reference.steps, 0);
    for (const RunRecord& run : result.runs) {
        ASSERT_TRUE(run.ok) << run.message;
        EXPECT_GT(run.steps, 0);
        EXPECT_GT(run.rhs_evaluations, run.steps);
        EXPECT_GT(run.wall_seconds, 0.0);
        std::printf("rtol %.0e: dx %.3e dv %.3e dT %.3e dH %.3e, %lld steps\n", run.rtol, run.position_error,
                    run.velocity_error, run.temperature_error, run.energy_error, (long long)run.steps);
    }
    for (std::size_t k = 1; k + 1 < rtols.size(); ++k) {
        EXPECT_LT(result.runs[k].position_error, 0.5 * result.runs[k - 1].position_error);
        EXPECT_LT(result.runs[k].velocity_error, 0.5 * result.runs[k - 1].velocity_error);
        EXPECT_LT(result.runs[k].temperature_error, 0.5 * result.runs[k - 1].temperature_error);
    }
    EXPECT_LT(result.runs[2].position_error, 1e-5);
    // The run at the reference tolerance is the reference run again: bit-identical.
    EXPECT_EQ(result.runs.back().position_error, 0.0);
    EXPECT_EQ(result.runs.back().velocity_error, 0.0);
    EXPECT_EQ(result.runs.back().temperature_error, 0.0);
    // The energy balance H(t) - H(0) = supplied (= 0 here) holds to the tolerance.
    EXPECT_LT(result.runs.back().energy_error, 1e-7);
    EXPECT_LT(result.runs[2].energy_error, result.runs[0].energy_error);
}

TEST(Compare, EnergyErrorCountsTheHeatAReservoirSupplies) {
    System system = small_crystal();
    Region left;
    left.hi.x() = 1.2;
    system.add_group("heater", left);
    ModelOptions model = dissipative_model();
    GroupCondition heater;
    heater.group = "heater";
    heater.hold_temperature = true;
    heater.temperature = 1.0;  // five times the crystal's: heat flows in
    model.conditions.push_back(heater);
    const ComparisonResult result =
        compare_integrators(system, model, base_options(), kEnd, {"cvode-bdf"}, {1e-4, 1e-8});
    const double supplied = result.reference.supplied;
    std::printf("supplied %.4g, energy errors %.3e %.3e\n", supplied, result.runs[0].energy_error,
                result.runs[1].energy_error);
    EXPECT_GT(supplied, 1e-2);
    EXPECT_NEAR(result.reference.energy_final - result.reference.energy_initial, supplied, 1e-6 * supplied);
    ASSERT_TRUE(result.runs[1].ok) << result.runs[1].message;
    EXPECT_LT(result.runs[1].energy_error, 1e-5 * supplied);  // without subtracting it: ~supplied
    EXPECT_LT(result.runs[1].energy_error, result.runs[0].energy_error);
}

TEST(Compare, FixedStepRunsOnceAndVerletErrorFallsWithTheSquareOfTheStep) {
    const ComparisonResult result =
        compare_integrators(small_crystal(), dissipative_model(), base_options(), kEnd,
                            {"verlet:dt=4e-3", "verlet:dt=2e-3", "verlet:dt=1e-3"}, {1e-4, 1e-6});
    ASSERT_EQ(result.runs.size(), 3u);  // one per dt, tolerances ignored
    for (const RunRecord& run : result.runs) {
        ASSERT_TRUE(run.ok) << run.message;
        EXPECT_TRUE(std::isnan(run.rtol));
        std::printf("%s: dx %.3e dv %.3e\n", run.method.c_str(), run.position_error, run.velocity_error);
    }
    EXPECT_DOUBLE_EQ(result.runs[1].dt, 2e-3);
    for (std::size_t k = 1; k < 3; ++k) {
        const double ratio = result.runs[k - 1].position_error / result.runs[k].position_error;
        EXPECT_GT(ratio, 3.0) << "second order: halving dt divides the error by about 4";
        EXPECT_LT(ratio, 5.5);
    }
}

TEST(Compare, AFailingRunIsReportedAndTheOthersStillRun) {
    IntegratorOptions base = base_options();
    base.max_steps = 20;  // far too few for arkode-erk to reach t_end at rtol 1e-8
    ComparisonResult result;
    int reported = 0;
    CompareOptions options;
    options.on_run = [&](const RunRecord&) { ++reported; };
    ASSERT_NO_THROW(result = compare_integrators(small_crystal(), dissipative_model(), base, kEnd,
                                                 {"arkode-erk", "verlet:dt=5e-2"}, {1e-8}, options));
    ASSERT_EQ(result.runs.size(), 2u);
    EXPECT_EQ(reported, 2);
    const RunRecord& erk = result.runs[0];
    EXPECT_FALSE(erk.ok);
    EXPECT_FALSE(erk.message.empty());
    EXPECT_TRUE(std::isnan(erk.position_error));
    EXPECT_TRUE(std::isnan(erk.energy_error));
    EXPECT_GT(erk.steps, 0);  // the work done before giving up is kept
    EXPECT_TRUE(result.runs[1].ok) << result.runs[1].message;  // its 10 steps are within the limit
}

std::vector<std::string> lines_of(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

TEST(Compare, CsvHasTheHeaderAndOneLinePerRun) {
    IntegratorOptions base = base_options();
    base.max_steps = 20;
    const ComparisonResult result = compare_integrators(small_crystal(), dissipative_model(), base, kEnd,
                                                        {"arkode-erk", "verlet:dt=5e-2"}, {1e-4, 1e-6});
    ASSERT_EQ(result.runs.size(), 3u);
    const std::string path = temp_path("runs.csv");
    write_comparison_csv(result, path);
    const std::vector<std::string> lines = lines_of(path);
    std::filesystem::remove(path);
    ASSERT_EQ(lines.size(), 1 + result.runs.size());
    EXPECT_EQ(lines[0], comparison_csv_header());
    EXPECT_EQ(lines[0],
              "method,rtol,dt,status,wall_seconds,steps,failed_steps,rhs_evaluations,jacobian_setups,"
              "newton_iterations,linear_iterations,position_error,velocity_error,temperature_error,energy_error,"
              "message");
    EXPECT_EQ(lines[1].rfind("arkode-erk,0.0001,,failed,", 0), 0u) << lines[1];
    EXPECT_EQ(lines[3].rfind("verlet:dt=5e-2,,0.05,ok,", 0), 0u) << lines[3];
    EXPECT_EQ(std::count(lines[3].begin(), lines[3].end(), ','), 15);  // 16 columns, empty message
    EXPECT_THROW(write_comparison_csv(result, "/nonexistent-dir/x.csv"), Error);
}

TEST(Compare, CachedReferenceIsReusedOnlyForTheSameInputs) {
    const std::string cache = temp_path("reference.h5");
    std::filesystem::remove(cache);
    CompareOptions options;
    options.reference_cache = cache;
    const System system = small_crystal();
    const ModelOptions model = dissipative_model();

    const ComparisonResult first =
        compare_integrators(system, model, base_options(), kEnd, {"cvode-bdf"}, {1e-5}, options);
    EXPECT_EQ(first.reference_computations, 1);
    EXPECT_FALSE(first.reference_from_cache);
    ASSERT_TRUE(std::filesystem::exists(cache));

    const ComparisonResult second =
        compare_integrators(system, model, base_options(), kEnd, {"cvode-bdf"}, {1e-5}, options);
    EXPECT_EQ(second.reference_computations, 0);
    EXPECT_TRUE(second.reference_from_cache);
    EXPECT_EQ(second.reference_key, first.reference_key);
    EXPECT_EQ(second.reference.x, first.reference.x);
    EXPECT_EQ(second.reference.v, first.reference.v);
    EXPECT_EQ(second.reference.T, first.reference.T);
    EXPECT_EQ(second.reference.energy_final, first.reference.energy_final);
    EXPECT_EQ(second.reference.steps, first.reference.steps);
    EXPECT_EQ(second.runs[0].position_error, first.runs[0].position_error);

    // Another input (a slightly different viscosity) misses the cache and rewrites it.
    ModelOptions other = model;
    other.dissipation.eta *= 1.0 + 1e-15;
    const ComparisonResult third =
        compare_integrators(system, other, base_options(), kEnd, {"cvode-bdf"}, {1e-5}, options);
    EXPECT_EQ(third.reference_computations, 1);
    EXPECT_NE(third.reference_key, first.reference_key);
    std::filesystem::remove(cache);
}

TEST(Compare, KeyChangesWithEveryKindOfInput) {
    const System system = small_crystal();
    const ModelOptions model = dissipative_model();
    const IntegratorOptions reference = reference_integrator_options(base_options(), CompareOptions{});
    EXPECT_EQ(reference.rtol, 1e-10);
    EXPECT_DOUBLE_EQ(reference.atol_position, 1e-12);  // scaled like rtol
    const std::string key = reference_key(system, model, reference, kEnd);
    EXPECT_EQ(key.size(), 16u);
    EXPECT_EQ(reference_key(system, model, reference, kEnd), key);

    System moved = system;
    moved.velocities()(1, 7) = std::nextafter(moved.velocities()(1, 7), 1.0);
    EXPECT_NE(reference_key(moved, model, reference, kEnd), key);
    ModelOptions heated = model;
    heated.heat.closure = HeatClosure::Consistent;
    EXPECT_NE(reference_key(system, heated, reference, kEnd), key);
    IntegratorOptions tighter = reference;
    tighter.rtol = 1e-11;
    EXPECT_NE(reference_key(system, model, tighter, kEnd), key);
    EXPECT_NE(reference_key(system, model, reference, 2 * kEnd), key);
}

// A shape wall's shape (down to a nested part) and side are inputs of the reference.
TEST(Compare, KeyChangesWithAShapeWallsShapeAndSide) {
    const System system = small_crystal();
    const IntegratorOptions reference = reference_integrator_options(base_options(), CompareOptions{});
    ModelOptions model = dissipative_model();
    WallParams wall;
    wall.potential = WallPotential::Harmonic;
    wall.shape =
        Shape::difference_of({Shape::box(2, Vec3(-1, -1, 0), Vec3(20, 20, 0)), Shape::ball(2, Vec3(3, 3, 0), 1.0)});
    model.walls = {wall};
    const std::string key = reference_key(system, model, reference, kEnd);
    ModelOptions outside = model;
    outside.walls[0].side = WallSide::Outside;
    EXPECT_NE(reference_key(system, outside, reference, kEnd), key);
    ModelOptions wider = model;
    wider.walls[0].shape->parts[1].radius = 1.1;
    EXPECT_NE(reference_key(system, wider, reference, kEnd), key);
    ModelOptions plane = model;
    plane.walls[0].shape.reset();
    EXPECT_NE(reference_key(system, plane, reference, kEnd), key);
}

TEST(Compare, RefusesToOverwriteAFileThatIsNotItsCache) {
    const std::string cache = temp_path("not-a-cache.h5");
    { std::ofstream(cache) << "precious data\n"; }
    CompareOptions options;
    options.reference_cache = cache;
    EXPECT_THROW(compare_integrators(small_crystal(), dissipative_model(), base_options(), kEnd, {"cvode-bdf"},
                                     {1e-5}, options),
                 Error);
    EXPECT_EQ(lines_of(cache), std::vector<std::string>{"precious data"});
    std::filesystem::remove(cache);
}

TEST(Compare, BadInputsThrowBeforeAnyRun) {
    const System system = small_crystal();
    const ModelOptions model = dissipative_model();
    EXPECT_THROW(compare_integrators(system, model, base_options(), kEnd, {}, {1e-6}), Error);
    EXPECT_THROW(compare_integrators(system, model, base_options(), kEnd, {"cvode-bdf"}, {}), Error);
    EXPECT_THROW(compare_integrators(system, model, base_options(), kEnd, {"cvode-bdf"}, {-1e-6}), Error);
    EXPECT_THROW(compare_integrators(system, model, base_options(), 0.0, {"cvode-bdf"}, {1e-6}), Error);
    EXPECT_THROW(compare_integrators(system, model, base_options(), kEnd, {"cvode-bdf", "nope"}, {1e-6}), Error);
    EXPECT_THROW(compare_integrators(system, model, base_options(), kEnd, {"verlet"}, {1e-6}), Error);
}

}  // namespace
}  // namespace mesotherm
