// The model driven by every integrator: conservation, energy balance with dissipation, the stiff
// viscous case, linear-solver agreement, and independence of concurrent simulations.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "mesotherm/error.hpp"
#include "mesotherm/simulation.hpp"
#include "support/configurations.hpp"
#include "linear/open_mpi_leak_hooks.hpp"

namespace mesotherm {
namespace {

System small_crystal(double speed) {
    // 30 particles in a periodic 2D hex crystal, warm and slightly disordered.
    LatticeSpec spec = testing::small_spec(2, 5, true);
    spec.cells = {5, 3, 1};
    return testing::disordered_crystal(spec, 0.05, 5, 0.2, 0.2, speed);
}

ModelOptions conservative_options() {
    ModelOptions o;
    o.potential.pair_cutoff = 1.8;
    o.potential.kernel_radius = 1.8;
    o.potential.mixing = MixingMode::Constant;
    o.potential.alpha = 0.5;
    return o;
}

ModelOptions dissipative_options(double eta) {
    ModelOptions o = conservative_options();
    o.dissipation_enabled = true;
    o.dissipation.eta = eta;
    o.dissipation.zeta = eta;
    o.dissipation.radius = 1.8;
    o.heat.conductivity = 0.5;
    o.heat.radius = 1.6;
    return o;
}

IntegratorOptions method_options(Method method, double rtol) {
    IntegratorOptions o;
    o.method = method;
    o.rtol = rtol;
    o.atol_position = o.atol_velocity = o.atol_temperature = rtol * 1e-2;
    o.max_steps = 1000000;
    if (method == Method::Verlet) o.dt = std::sqrt(rtol) * 0.5;  // tighter "tolerance", smaller step
    return o;
}

double energy_drift(const ModelOptions& model, const IntegratorOptions& integrator, double t_end) {
    Simulation sim(small_crystal(0.3), model, integrator);
    const double h0 = sim.energy().total();
    sim.advance_to(t_end);
    return std::abs(sim.energy().total() - h0);
}

class EveryMethod : public ::testing::TestWithParam<Method> {};

TEST_P(EveryMethod, ConservesEnergyWithinABoundThatShrinksWithTolerance) {
    const Method method = GetParam();
    const double loose = energy_drift(conservative_options(), method_options(method, 1e-4), 1.5);
    const double tight = energy_drift(conservative_options(), method_options(method, 1e-7), 1.5);
    EXPECT_LT(tight, loose) << to_string(method);
    EXPECT_LT(tight, 1e-4) << to_string(method);
}

TEST_P(EveryMethod, DissipationTurnsKineticEnergyIntoHeatAtConstantTotal) {
    const Method method = GetParam();
    Simulation sim(small_crystal(0.3), dissipative_options(0.5), method_options(method, 1e-7));
    const EnergyParts start = sim.energy();
    sim.advance_to(1.0);
    const EnergyParts end = sim.energy();
    const double dissipated = sim.flows().dissipated;
    EXPECT_GT(dissipated, 0.05 * start.kinetic) << to_string(method);
    EXPECT_LT(end.kinetic, start.kinetic);
    EXPECT_NEAR(end.thermal - start.thermal, dissipated, 1e-3 * dissipated);
    EXPECT_LT(std::abs(end.total() - start.total()), 1e-3 * dissipated) << to_string(method);
}

INSTANTIATE_TEST_SUITE_P(Methods, EveryMethod,
                         ::testing::Values(Method::CvodeBdf, Method::CvodeAdams, Method::ArkodeErk, Method::ArkodeDirk,
                                           Method::ArkodeImex, Method::Verlet),
                         [](const auto& info) {
                             std::string s = to_string(info.param);
                             for (char& c : s) if (c == '-') c = '_';
                             return s;
                         });

double stiffest_rate(Model& model, const Vector& y);

IntegratorOptions verlet_options(double dt, VerletScheme scheme, double lambda = 0.5) {
    IntegratorOptions o = method_options(Method::Verlet, 1e-6);
    o.dt = dt;
    o.verlet_scheme = scheme;
    o.verlet_lambda = lambda;
    return o;
}

TEST(VerletSchemes, ConservativeRunsAreTheSameClassicVerletBitForBit) {
    Simulation a(small_crystal(0.3), conservative_options(), verlet_options(2e-3, VerletScheme::PredictorCorrector));
    Simulation b(small_crystal(0.3), conservative_options(), verlet_options(2e-3, VerletScheme::GrootWarren, 0.65));
    a.advance_to(1.0);
    b.advance_to(1.0);
    ASSERT_EQ(a.layout().size(), b.layout().size());
    EXPECT_EQ(std::memcmp(a.state(), b.state(), sizeof(double) * std::size_t(a.layout().size())), 0);
    EXPECT_EQ(a.stats().rhs_evaluations, 1 + a.stats().steps);
    EXPECT_EQ(b.stats().rhs_evaluations, a.stats().rhs_evaluations);
    EXPECT_EQ(b.stats().model_evaluations, a.stats().model_evaluations);
}

/// A crystal with every kind of boundary flow: a held wall (moving, at a held temperature) and
/// an external force on the top rows.
System bounded_crystal() {
    System s = small_crystal(0.3);
    Region bottom;
    bottom.hi[1] = s.box().lo[1] + 1.0;
    Region top;
    top.lo[1] = s.box().hi[1] - 1.2;
    s.add_group("bottom", bottom);
    s.add_group("top", top);
    return s;
}

ModelOptions bounded_options(double eta) {
    ModelOptions o = dissipative_options(eta);
    GroupCondition wall;
    wall.group = "bottom";
    wall.hold_velocity = true;
    wall.velocity = Vec3(0.2, 0.0, 0.0);
    wall.hold_temperature = true;
    wall.temperature = 0.3;
    GroupCondition push;
    push.group = "top";
    push.force = Vec3(0.1, -0.05, 0.0);
    o.conditions = {wall, push};
    return o;
}

/// |H(t) - H(0) - supplied|, the defect of the model's energy budget (docs/theory.md), over
/// the dissipated energy, after a run to @p t_end; and the evaluations per step.
struct Budget {
    double defect = 0.0;
    double dissipated = 0.0;
    double evaluations_per_step = 0.0;
};

Budget budget_of(const IntegratorOptions& o, double eta, double t_end) {
    Simulation sim(bounded_crystal(), bounded_options(eta), o);
    const double h0 = sim.energy().total();
    sim.advance_to(t_end);
    Budget b;
    b.dissipated = sim.flows().dissipated;
    b.defect = std::abs(sim.energy().total() - h0 - sim.flows().supplied());
    const IntegratorStats s = sim.stats();
    b.evaluations_per_step = double(s.rhs_evaluations + s.model_evaluations) / double(s.steps);
    return b;
}

TEST(VerletSchemes, EnergyBudgetClosesAtEachSchemesOrderWithOneEvaluationPerStep) {
    // Held wall (prescribed work), held temperature (reservoir heat), external force: the
    // budget H(t) - H(0) = supplied closes to the truncation error of each scheme. groot-warren
    // hands the model's bookkeeping its evaluated state, so it costs one evaluation per step.
    const double eta = 20.0, t_end = 0.5;
    Model probe(bounded_crystal(), bounded_options(eta));
    std::printf("stiffest rate of the velocity block %.4g\n", stiffest_rate(probe, probe.initial_state()));
    struct Case {
        VerletScheme scheme;
        double lambda;
        double order;
        double evaluations;
    };
    for (const Case& c : {Case{VerletScheme::PredictorCorrector, 0.5, 2.0, 2.0}, Case{VerletScheme::GrootWarren, 1.0, 2.0, 1.0},
                          Case{VerletScheme::GrootWarren, 0.5, 1.0, 1.0}}) {
        const std::string name = to_string(c.scheme) + " lambda " + std::to_string(c.lambda);
        const Budget coarse = budget_of(verlet_options(2e-3, c.scheme, c.lambda), eta, t_end);
        const Budget fine = budget_of(verlet_options(1e-3, c.scheme, c.lambda), eta, t_end);
        const double order = std::log2(coarse.defect / fine.defect);
        std::printf("%s: budget defect / dissipated %.3e (dt 2e-3) %.3e (dt 1e-3), order %.2f; %.3f evaluations "
                    "per step\n",
                    name.c_str(), coarse.defect / coarse.dissipated, fine.defect / fine.dissipated, order,
                    fine.evaluations_per_step);
        EXPECT_GT(fine.dissipated, 0.0) << name;
        // dt |eig J_vv| = 0.14 here: the defect stays below 5e-4 of the dissipated energy at second
        // order, below 2e-2 at first order.
        EXPECT_LT(fine.defect, (c.order == 2.0 ? 5e-4 : 2e-2) * fine.dissipated) << name;
        EXPECT_NEAR(order, c.order, 0.3 * c.order) << name;
        EXPECT_LT(fine.evaluations_per_step, c.evaluations + 0.02) << name;
    }
}

/// Largest |eigenvalue| of the velocity-velocity block of the Jacobian at @p y.
double stiffest_rate(Model& model, const Vector& y) {
    CsrMatrix jac;
    model.jacobian(0.0, y.data(), RhsPart::Full, jac);
    const StateLayout L = model.layout();
    const auto n = L.block_size(Block::Velocity), off = L.offset(Block::Velocity);
    Eigen::MatrixXd vv = Eigen::MatrixXd::Zero(n, n);
    for (std::int64_t r = 0; r < n; ++r)
        for (std::int64_t k = jac.row_start[off + r]; k < jac.row_start[off + r + 1]; ++k) {
            const std::int64_t c = jac.col_index[k] - off;
            if (c >= 0 && c < n) vv(r, c) = jac.values[k];
        }
    return vv.eigenvalues().cwiseAbs().maxCoeff();
}

double rms_difference(const Matrix& a, const Matrix& b) {
    return std::sqrt((a - b).squaredNorm() / double(a.size()));
}

/// The linear solves an implicit run can use: the default (dense or KLU at these sizes) and
/// GMRES preconditioned by AMG on the stiff blocks (the path of large systems, forced here), with
/// the default velocity block (scalar) and with the exact one.
struct SolverChoice {
    const char* name;
    bool amg;
    VelocityBlock block = ModelOptions{}.velocity_block;
};

std::vector<SolverChoice> solver_choices() {
    return {{"default direct solver", false},
            {"gmres + amg (default velocity block)", true},
            {"gmres + amg (exact velocity block)", true, VelocityBlock::Exact}};
}

ModelOptions with(ModelOptions o, const SolverChoice& solver) {
    if (solver.amg) o.block_solver = BlockSolver::Amg;
    o.velocity_block = solver.block;
    return o;
}

IntegratorOptions with(IntegratorOptions o, const SolverChoice& solver) {
    if (solver.amg) o.linear_solver = LinearSolver::Gmres;
    return o;
}

TEST(StiffViscousCase, ImplicitMethodsNeedAHundredTimesFewerStepsThanStableVerlet) {
#ifdef MESOTHERM_SANITIZED_BUILD
    // It counts the steps of long runs (157 s under ASan); the paths it takes run there in the
    // faster ImplicitMethods.* and Verlet tests (docs/hardening.md).
    GTEST_SKIP() << "step counts of long runs: the Release pass checks them";
#endif
    const ModelOptions model = dissipative_options(4.0e5);
    const double t_end = 2.0;
    Model probe(small_crystal(0.3), model);
    const double rate = stiffest_rate(probe, probe.initial_state());
    const double verlet_limit = 2.0 / rate;  // explicit damping is stable only for dt * rate < 2
    const double verlet_steps = t_end / verlet_limit;
    std::printf("stiffest rate %.4g, verlet stable dt <= %.3g, >= %.0f steps\n", rate, verlet_limit, verlet_steps);
    ASSERT_GT(t_end / verlet_limit, 1000.0);  // the case really is stiff

    // Verlet is indeed unstable above the limit and stable below it.
    {
        IntegratorOptions o = method_options(Method::Verlet, 1e-6);
        o.dt = 1.5 * verlet_limit;
        bool blew_up = false;
        try {
            Simulation sim(small_crystal(0.3), model, o);
            sim.advance_to(200 * o.dt);
            blew_up = !(sim.energy().kinetic < 1e3);
        } catch (const Error&) {
            blew_up = true;
        }
        EXPECT_TRUE(blew_up);
        o.dt = 0.5 * verlet_limit;
        Simulation sim(small_crystal(0.3), model, o);
        sim.advance_to(200 * o.dt);
        EXPECT_LT(sim.energy().kinetic, 1.0);
    }

    IntegratorOptions reference_options = method_options(Method::CvodeBdf, 1e-10);
    Simulation reference(small_crystal(0.0), model, reference_options);
    reference.advance_to(t_end);
    for (Method method : {Method::CvodeBdf, Method::ArkodeImex, Method::ArkodeDirk})
        for (const SolverChoice& solver : solver_choices()) {
            const std::string name = to_string(method) + " + " + solver.name;
            Simulation sim(small_crystal(0.0), with(model, solver), with(method_options(method, 1e-6), solver));
            sim.advance_to(t_end);
            const double steps = double(sim.stats().steps);
            std::printf("%s: %.0f steps\n", name.c_str(), steps);
            EXPECT_LT(100.0 * steps, verlet_steps) << name;
            const double scale =
                std::sqrt(reference.velocities().squaredNorm() / double(reference.velocities().size()));
            EXPECT_LT(rms_difference(sim.positions(), reference.positions()), 1e-4) << name;
            EXPECT_LT(rms_difference(sim.velocities(), reference.velocities()), 1e-4 * std::max(scale, 1e-2)) << name;
            EXPECT_LT(rms_difference(sim.temperatures(), reference.temperatures()), 1e-4) << name;
            if (solver.amg) {
                EXPECT_GT(sim.stats().preconditioner_setups, 0) << name;
                EXPECT_GT(sim.stats().preconditioner_rescales, 0) << name << ": SUNDIALS' jok was never taken";
            }
        }
}

TEST(ImplicitMethods, DissipationTurnsKineticEnergyIntoHeatWithEveryLinearSolver) {
    for (Method method : {Method::CvodeBdf, Method::ArkodeImex, Method::ArkodeDirk})
        for (const SolverChoice& solver : solver_choices()) {
            const std::string name = to_string(method) + " + " + solver.name;
            Simulation sim(small_crystal(0.3), with(dissipative_options(0.5), solver),
                           with(method_options(method, 1e-7), solver));
            const EnergyParts start = sim.energy();
            sim.advance_to(1.0);
            const EnergyParts end = sim.energy();
            const double dissipated = sim.flows().dissipated;
            EXPECT_GT(dissipated, 0.05 * start.kinetic) << name;
            EXPECT_NEAR(end.thermal - start.thermal, dissipated, 1e-3 * dissipated) << name;
            EXPECT_LT(std::abs(end.total() - start.total()), 1e-3 * dissipated) << name;
        }
}

TEST(CrystalLinearSolvers, KluAndDenseGiveTheSameTrajectory) {
    IntegratorOptions dense = method_options(Method::CvodeBdf, 1e-8);
    dense.linear_solver = LinearSolver::Dense;
    IntegratorOptions klu = dense;
    klu.linear_solver = LinearSolver::Klu;
    Simulation a(small_crystal(0.3), dissipative_options(5.0), dense);
    Simulation b(small_crystal(0.3), dissipative_options(5.0), klu);
    a.advance_to(0.5);
    b.advance_to(0.5);
    EXPECT_LT(rms_difference(a.positions(), b.positions()), 1e-6);
    EXPECT_LT(rms_difference(a.temperatures(), b.temperatures()), 1e-6);
    EXPECT_GT(b.stats().klu_symbolic_analyses, 0);
}

TEST(CrystalLinearSolvers, PreconditionedGmresNeedsFewerIterations) {
    IntegratorOptions plain = method_options(Method::CvodeBdf, 1e-6);
    plain.linear_solver = LinearSolver::Gmres;
    plain.use_preconditioner = false;
    IntegratorOptions preconditioned = plain;
    preconditioned.use_preconditioner = true;
    Simulation a(small_crystal(0.3), dissipative_options(50.0), plain);
    Simulation b(small_crystal(0.3), dissipative_options(50.0), preconditioned);
    a.advance_to(0.5);
    b.advance_to(0.5);
    std::printf("GMRES linear iterations: %lld without, %lld with the preconditioner\n",
                static_cast<long long>(a.stats().linear_iterations), static_cast<long long>(b.stats().linear_iterations));
    EXPECT_LT(b.stats().linear_iterations, a.stats().linear_iterations);
    EXPECT_LT(rms_difference(a.positions(), b.positions()), 1e-4);
}

// Either side of preconditioning solves the same ODE; a tighter linear tolerance costs Krylov
// iterations per Newton iteration; right preconditioning (the default) tests the true residual,
// so a loose one costs it fewer steps than left; the failed steps are the sum of their causes.
TEST(CrystalLinearSolvers, LeftAndRightPreconditioningGiveTheSameTrajectory) {
    const ModelOptions model = dissipative_options(500.0);
    IntegratorOptions reference_options = method_options(Method::CvodeBdf, 1e-10);
    reference_options.linear_solver = LinearSolver::Klu;
    Simulation reference(small_crystal(0.3), model, reference_options);
    reference.advance_to(0.5);
    std::vector<IntegratorStats> stats;
    for (PreconditionerSide side : {PreconditionerSide::Right, PreconditionerSide::Left}) {
        for (double linear_tolerance : {0.005, 0.05, 0.5}) {
            IntegratorOptions o = method_options(Method::CvodeBdf, 1e-6);
            o.linear_solver = LinearSolver::Gmres;
            o.preconditioner_side = side;
            o.linear_tolerance = linear_tolerance;
            Simulation sim(small_crystal(0.3), model, o);
            sim.advance_to(0.5);
            const std::string name = to_string(side) + ", linear tolerance " + std::to_string(linear_tolerance);
            const IntegratorStats s = sim.stats();
            std::printf("%s: %lld steps, %lld Newton, %lld Krylov\n", name.c_str(), static_cast<long long>(s.steps),
                        static_cast<long long>(s.newton_iterations), static_cast<long long>(s.linear_iterations));
            EXPECT_LT(rms_difference(sim.positions(), reference.positions()), 1e-4) << name;
            EXPECT_LT(rms_difference(sim.temperatures(), reference.temperatures()), 1e-4) << name;
            EXPECT_EQ(s.failed_steps, s.error_test_failures + s.convergence_failures) << name;
            stats.push_back(s);
        }
    }
    const auto krylov_per_newton = [](const IntegratorStats& s) {
        return double(s.linear_iterations) / double(s.newton_iterations);
    };
    EXPECT_GT(krylov_per_newton(stats[0]), krylov_per_newton(stats[1])) << "right: 0.005 against 0.05";
    EXPECT_GT(krylov_per_newton(stats[1]), krylov_per_newton(stats[2])) << "right: 0.05 against 0.5";
    // An inexact linear solve costs the left-preconditioned run steps: it tests the preconditioned
    // residual, so its Newton corrections are worse than they look (measured: 791 against 361).
    EXPECT_GT(stats[5].steps, 3 * stats[2].steps / 2) << "left against right at linear tolerance 0.5";
}

TEST(Concurrency, TwoSimulationsOnTwoThreadsGetWhatTheyGetAlone) {
    auto run = [](double eta, Method method) {
        Simulation sim(small_crystal(0.3), dissipative_options(eta), method_options(method, 1e-7));
        sim.advance_to(0.5);
        return Vector(Eigen::Map<const Vector>(sim.state(), sim.layout().size()));
    };
    const Vector alone_a = run(2.0, Method::CvodeBdf);
    const Vector alone_b = run(0.5, Method::ArkodeImex);
    Vector threaded_a, threaded_b;
    std::thread ta([&] { threaded_a = run(2.0, Method::CvodeBdf); });
    std::thread tb([&] { threaded_b = run(0.5, Method::ArkodeImex); });
    ta.join();
    tb.join();
    EXPECT_EQ(alone_a, threaded_a);
    EXPECT_EQ(alone_b, threaded_b);
}

}  // namespace
}  // namespace mesotherm
