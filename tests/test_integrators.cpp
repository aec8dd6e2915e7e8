// Every integrator back end on the damped, heated oscillator chain: analytic agreement,
// energy conservation, statistics; plus linear-solver, error-reporting, stiffness and
// thread-isolation checks.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "mesotherm/error.hpp"
#include "mesotherm/integrator.hpp"
#include "problems/failing_problem.hpp"
#include "problems/oscillator_chain.hpp"

namespace mesotherm {
namespace {

using testing::ChainParameters;
using testing::FailingProblem;
using testing::FailureKind;
using testing::OscillatorChain;

struct BackEnd {
    const char* name;
    Method method;
    LinearSolver solver;
    bool stop_at_output = true;
};

std::ostream& operator<<(std::ostream& os, const BackEnd& b) { return os << b.name; }

/// Options at an accuracy level: rtol for adaptive methods; for verlet the step dt is
/// derived so that the two levels used below differ by a factor 4 in dt.
IntegratorOptions options_for(const BackEnd& b, double rtol) {
    IntegratorOptions o;
    o.method = b.method;
    o.linear_solver = b.solver;
    o.stop_at_output = b.stop_at_output;
    o.rtol = rtol;
    o.atol_position = o.atol_velocity = o.atol_temperature = 1e-2 * rtol;
    if (b.method == Method::Verlet) o.dt = rtol >= 1e-5 ? 1e-2 : 2.5e-3;
    return o;
}

constexpr double kLoose = 1e-5;
constexpr double kTight = 1e-8;

struct RunResult {
    double max_state_error = 0.0;   ///< |x, v - exact| over the outputs
    double max_heat_error = 0.0;    ///< |sum c_T T - (H0 - E_mech exact)|
    double max_energy_drift = 0.0;  ///< |H - H0| / H0
    double final_mechanical = 0.0;
    double initial_mechanical = 0.0;
    IntegratorStats stats;
    std::vector<double> final_state;
};

RunResult run_chain(ChainParameters p, const IntegratorOptions& o, double t_end = 4.0, int outputs = 8) {
    OscillatorChain chain(p);
    const std::vector<double> y0 = chain.initial_state();
    const double h0 = chain.energy(0.0, y0.data());
    auto integrator = Integrator::create(chain, o, 0.0, y0.data());
    RunResult r;
    r.initial_mechanical = chain.mechanical_energy(y0.data());
    const auto n = y0.size();
    const auto mechanical_size = static_cast<std::size_t>(chain.layout().offset(Block::Temperature));
    for (int k = 1; k <= outputs; ++k) {
        const double t = t_end * k / outputs;
        integrator->advance_to(t);
        EXPECT_EQ(integrator->time(), t);
        const double* y = integrator->state();
        const std::vector<double> exact = chain.exact_mechanics(t, y0);
        for (std::size_t i = 0; i < mechanical_size; ++i)
            r.max_state_error = std::max(r.max_state_error, std::abs(y[i] - exact[i]));
        const double exact_heat = h0 - chain.mechanical_energy(exact.data());
        r.max_heat_error = std::max(r.max_heat_error, std::abs(chain.heat(y) - exact_heat));
        r.max_energy_drift = std::max(r.max_energy_drift, std::abs(chain.energy(t, y) - h0) / h0);
    }
    r.final_mechanical = chain.mechanical_energy(integrator->state());
    r.stats = integrator->stats();
    r.final_state.assign(integrator->state(), integrator->state() + n);
    EXPECT_EQ(chain.accepted_steps(), r.stats.steps) << "step_accepted() must follow every internal step";
    return r;
}

ChainParameters damped_chain() {
    ChainParameters p;
    p.damping = 0.15;
    p.conductance = 0.3;
    return p;
}

class EveryBackEnd : public ::testing::TestWithParam<BackEnd> {};

TEST_P(EveryBackEnd, AgreesWithAnalyticSolution) {
    const RunResult loose = run_chain(damped_chain(), options_for(GetParam(), kLoose));
    const RunResult tight = run_chain(damped_chain(), options_for(GetParam(), kTight));
    std::printf("%-28s error loose %.2e tight %.2e  heat error tight %.2e  steps %lld\n", GetParam().name,
                loose.max_state_error, tight.max_state_error, tight.max_heat_error,
                static_cast<long long>(tight.stats.steps));
    EXPECT_LT(tight.max_state_error, 1e-4);
    EXPECT_LT(tight.max_state_error, loose.max_state_error / 8.0) << "error must shrink with the tolerance";
    EXPECT_LT(tight.max_heat_error, 1e-4);
}

TEST_P(EveryBackEnd, ConservesEnergyWithoutDamping) {
    ChainParameters p;
    p.conductance = 0.3;  // conduction moves heat but conserves it
    const RunResult loose = run_chain(p, options_for(GetParam(), kLoose));
    const RunResult tight = run_chain(p, options_for(GetParam(), kTight));
    std::printf("%-28s energy drift loose %.2e tight %.2e\n", GetParam().name, loose.max_energy_drift,
                tight.max_energy_drift);
    EXPECT_LT(tight.max_energy_drift, 1e-5);
    EXPECT_LT(tight.max_energy_drift, loose.max_energy_drift / 5.0);
}

TEST_P(EveryBackEnd, DissipatedEnergyReappearsAsHeat) {
    ChainParameters p = damped_chain();
    p.damping = 0.5;
    const RunResult tight = run_chain(p, options_for(GetParam(), kTight), 6.0, 6);
    EXPECT_LT(tight.final_mechanical, 0.5 * tight.initial_mechanical) << "damping must matter in this test";
    EXPECT_LT(tight.max_energy_drift, 1e-5);
}

TEST_P(EveryBackEnd, StepResetAndStatistics) {
    OscillatorChain chain(damped_chain());
    const std::vector<double> y0 = chain.initial_state();
    auto integrator = Integrator::create(chain, options_for(GetParam(), 1e-6), 0.0, y0.data());
    integrator->step();
    const double t1 = integrator->time();
    EXPECT_GT(t1, 0.0);
    integrator->step();
    EXPECT_GT(integrator->time(), t1);
    integrator->advance_to(1.0);
    const IntegratorStats s = integrator->stats();
    EXPECT_GT(s.steps, 2);
    EXPECT_GE(s.rhs_evaluations, s.steps);
    EXPECT_GT(s.total_seconds, 0.0);
    EXPECT_GE(s.total_seconds, s.rhs_seconds);
    const bool implicit = GetParam().method == Method::CvodeBdf || GetParam().method == Method::ArkodeDirk ||
                          GetParam().method == Method::ArkodeImex;
    if (implicit) EXPECT_GT(s.newton_iterations, 0);
    if (implicit) EXPECT_GT(s.linear_solve_seconds, 0.0);
    if (implicit && GetParam().solver != LinearSolver::Gmres) EXPECT_GT(s.jacobian_seconds, 0.0);
    if (implicit && GetParam().solver != LinearSolver::Gmres) EXPECT_GT(s.jacobian_setups, 0);
    if (GetParam().solver == LinearSolver::Gmres) {
        EXPECT_GT(s.linear_iterations, 0);
        EXPECT_GT(s.preconditioner_solves, 0);
    }
    if (GetParam().solver == LinearSolver::Klu) EXPECT_EQ(s.klu_symbolic_analyses, 1);

    // A reset to the initial state reproduces the run from scratch.
    integrator->reset(0.0, y0.data());
    EXPECT_EQ(integrator->time(), 0.0);
    EXPECT_EQ(integrator->stats().steps, 0);
    integrator->advance_to(1.0);
    auto fresh_chain = OscillatorChain(damped_chain());
    auto fresh = Integrator::create(fresh_chain, options_for(GetParam(), 1e-6), 0.0, y0.data());
    fresh->advance_to(1.0);
    for (std::size_t i = 0; i < y0.size(); ++i) EXPECT_NEAR(integrator->state()[i], fresh->state()[i], 1e-12);
}

TEST_P(EveryBackEnd, StepLimitsAreHonoured) {
    if (GetParam().method == Method::Verlet) GTEST_SKIP() << "verlet has a fixed step";
    OscillatorChain chain(damped_chain());
    const std::vector<double> y0 = chain.initial_state();
    IntegratorOptions o = options_for(GetParam(), 1e-4);
    o.max_step = 0.01;
    o.initial_step = 1e-3;
    auto integrator = Integrator::create(chain, o, 0.0, y0.data());
    integrator->step();
    EXPECT_NEAR(integrator->time(), 1e-3, 1e-12) << "the first step is initial_step";
    integrator->advance_to(1.0);
    EXPECT_GE(integrator->stats().steps, 100) << "steps of at most max_step = 0.01";
}

TEST_P(EveryBackEnd, TwoThreadsGetTheirSolitaryResults) {
    ChainParameters a = damped_chain();
    ChainParameters b = damped_chain();
    b.damping = 0.4;
    b.particles = 5;
    const IntegratorOptions o = options_for(GetParam(), 1e-7);
    const std::vector<double> alone_a = run_chain(a, o).final_state;
    const std::vector<double> alone_b = run_chain(b, o).final_state;
    std::vector<double> threaded_a, threaded_b;
    std::thread ta([&] { threaded_a = run_chain(a, o).final_state; });
    std::thread tb([&] { threaded_b = run_chain(b, o).final_state; });
    ta.join();
    tb.join();
    EXPECT_EQ(threaded_a, alone_a);
    EXPECT_EQ(threaded_b, alone_b);
}

TEST_P(EveryBackEnd, TooMuchWorkIsAClearError) {
    OscillatorChain chain(damped_chain());
    const std::vector<double> y0 = chain.initial_state();
    IntegratorOptions o = options_for(GetParam(), 1e-8);
    o.max_steps = 5;
    auto integrator = Integrator::create(chain, o, 0.0, y0.data());
    try {
        integrator->advance_to(50.0);
        FAIL() << "expected a too-much-work error";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("too much work"), std::string::npos) << what;
        EXPECT_NE(what.find("max_steps"), std::string::npos) << what;
        if (GetParam().method != Method::Verlet)
            EXPECT_NE(what.find("_TOO_MUCH_WORK"), std::string::npos) << what;
    }
}

TEST_P(EveryBackEnd, FailingRhsNamesTimeCauseAndReturnCode) {
    const bool cvode = GetParam().method == Method::CvodeBdf || GetParam().method == Method::CvodeAdams;
    const bool verlet = GetParam().method == Method::Verlet;
    for (FailureKind kind : {FailureKind::Throw, FailureKind::NotANumber, FailureKind::Fatal}) {
        OscillatorChain chain(damped_chain());
        FailingProblem failing(chain, 0.5, kind);
        const std::vector<double> y0 = chain.initial_state();
        IntegratorOptions o = options_for(GetParam(), 1e-6);
        o.max_steps = 500;  // a recoverable failure from t = 0.5 on makes the steps shrink forever
        auto integrator = Integrator::create(failing, o, 0.0, y0.data());
        integrator->advance_to(0.25);  // fine before the failure time
        try {
            integrator->advance_to(1.0);
            FAIL() << "expected the failing right-hand side to stop the integration";
        } catch (const Error& e) {
            const std::string what = e.what();
            std::printf("%-28s %s\n", GetParam().name, what.c_str());
            EXPECT_NE(what.find("t = 0."), std::string::npos) << what;
            const char* cause = kind == FailureKind::Throw        ? "synthetic failure"
                                : kind == FailureKind::NotANumber ? "not finite"
                                                                  : "synthetic fatal failure";
            EXPECT_NE(what.find(cause), std::string::npos) << what;
            if (!verlet) EXPECT_NE(what.find(cvode ? "CV_" : "ARK_"), std::string::npos) << what;
            // CVODE's fixed-point corrector treats every RHS failure as a convergence failure
            // (retry smaller), so there the fatal case ends as too much work, cause named.
            const bool fixed_point = GetParam().method == Method::CvodeAdams && GetParam().solver == LinearSolver::Automatic;
            if (kind == FailureKind::Fatal && !verlet && !fixed_point)
                EXPECT_NE(what.find("RHSFUNC_FAIL"), std::string::npos) << what;
        } catch (const std::exception& e) {
            if (!(verlet && kind == FailureKind::Fatal)) ADD_FAILURE() << "not a mesotherm::Error: " << e.what();
        }
        // After the failure the integrator shows its last good step.
        EXPECT_GE(integrator->time(), 0.25);
        EXPECT_LE(integrator->time(), 0.5);
        for (std::size_t i = 0; i < y0.size(); ++i) ASSERT_TRUE(std::isfinite(integrator->state()[i]));
        if (!verlet) {
            const std::vector<double> good(integrator->state(), integrator->state() + y0.size());
            const std::vector<double> exact = chain.exact_mechanics(integrator->time(), y0);
            EXPECT_NEAR(good[0], exact[0], 1e-4) << "state() must belong to time()";
        }
    }
}

INSTANTIATE_TEST_SUITE_P(
    Integrators, EveryBackEnd,
    ::testing::Values(BackEnd{"cvode_bdf_dense", Method::CvodeBdf, LinearSolver::Dense},
                      BackEnd{"cvode_bdf_klu", Method::CvodeBdf, LinearSolver::Klu},
                      BackEnd{"cvode_bdf_gmres", Method::CvodeBdf, LinearSolver::Gmres},
                      BackEnd{"cvode_bdf_auto_interpolated", Method::CvodeBdf, LinearSolver::Automatic, false},
                      BackEnd{"cvode_adams_fixed_point", Method::CvodeAdams, LinearSolver::Automatic},
                      BackEnd{"cvode_adams_dense", Method::CvodeAdams, LinearSolver::Dense},
                      BackEnd{"arkode_erk", Method::ArkodeErk, LinearSolver::Automatic},
                      BackEnd{"arkode_erk_interpolated", Method::ArkodeErk, LinearSolver::Automatic, false},
                      BackEnd{"arkode_dirk_dense", Method::ArkodeDirk, LinearSolver::Dense},
                      BackEnd{"arkode_dirk_klu", Method::ArkodeDirk, LinearSolver::Klu},
                      BackEnd{"arkode_imex_dense", Method::ArkodeImex, LinearSolver::Dense},
                      BackEnd{"arkode_imex_klu_interpolated", Method::ArkodeImex, LinearSolver::Klu, false},
                      BackEnd{"arkode_imex_gmres", Method::ArkodeImex, LinearSolver::Gmres},
                      BackEnd{"verlet", Method::Verlet, LinearSolver::Automatic}),
    [](const ::testing::TestParamInfo<BackEnd>& info) { return std::string(info.param.name); });

// ---------------------------------------------------------------------------------------

TEST(IntegratorOptions, NamesRoundTrip) {
    for (Method m : {Method::CvodeBdf, Method::CvodeAdams, Method::ArkodeErk, Method::ArkodeDirk,
                     Method::ArkodeImex, Method::Verlet})
        EXPECT_EQ(parse_method(to_string(m)), m);
    for (LinearSolver s : {LinearSolver::Automatic, LinearSolver::Dense, LinearSolver::Klu, LinearSolver::Gmres})
        EXPECT_EQ(parse_linear_solver(to_string(s)), s);
    EXPECT_EQ(to_string(Method::ArkodeImex), "arkode-imex");
    EXPECT_EQ(to_string(LinearSolver::Automatic), "auto");
    try {
        parse_method("rk45");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("cvode-bdf"), std::string::npos) << e.what();
    }
    EXPECT_THROW(parse_linear_solver("lapack"), Error);
}

TEST(IntegratorOptions, ValidateRejectsInconsistentOptions) {
    IntegratorOptions o;
    EXPECT_NO_THROW(o.validate());
    auto rejected = [](IntegratorOptions bad) { EXPECT_THROW(bad.validate(), Error); };
    IntegratorOptions bad = o;
    bad.rtol = 0.0;
    rejected(bad);
    bad = o;
    bad.atol_temperature = -1.0;
    rejected(bad);
    bad = o;
    bad.method = Method::Verlet;  // dt missing
    rejected(bad);
    bad.dt = 1e-3;
    EXPECT_NO_THROW(bad.validate());
    bad.linear_solver = LinearSolver::Klu;  // explicit method with a linear solver
    rejected(bad);
    bad = o;
    bad.dt = 0.1;  // cvode is adaptive only
    rejected(bad);
    bad = o;
    bad.implicit_is_linear = true;  // ARKODE only
    rejected(bad);
    bad = o;
    bad.max_steps = 0;
    rejected(bad);
}

TEST(OscillatorChainProblem, JacobianMatchesFiniteDifferences) {
    ChainParameters p = damped_chain();
    OscillatorChain chain(p);
    std::vector<double> y = chain.initial_state();
    const auto n = y.size();
    for (RhsPart part : {RhsPart::Full, RhsPart::Explicit, RhsPart::Implicit}) {
        CsrMatrix jac;
        chain.jacobian(0.0, y.data(), part, jac);
        std::vector<double> plus(n), minus(n);
        for (std::size_t c = 0; c < n; ++c) {
            const double h = 1e-6;
            std::vector<double> yp = y, ym = y;
            yp[c] += h;
            ym[c] -= h;
            chain.rhs(0.0, yp.data(), plus.data(), part);
            chain.rhs(0.0, ym.data(), minus.data(), part);
            for (std::size_t r = 0; r < n; ++r) {
                const double fd = (plus[r] - minus[r]) / (2 * h);
                double entry = 0.0;
                for (auto k = jac.row_start[r]; k < jac.row_start[r + 1]; ++k)
                    if (jac.col_index[k] == static_cast<std::int64_t>(c)) entry = jac.values[k];
                EXPECT_NEAR(entry, fd, 1e-7) << "row " << r << " col " << c << " part " << int(part);
            }
        }
        // The split adds up to the whole.
    }
    std::vector<double> full(n), expl(n), impl(n);
    chain.rhs(0.0, y.data(), full.data(), RhsPart::Full);
    chain.rhs(0.0, y.data(), expl.data(), RhsPart::Explicit);
    chain.rhs(0.0, y.data(), impl.data(), RhsPart::Implicit);
    for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(full[i], expl[i] + impl[i], 1e-14);
}

TEST(ChainLinearSolvers, KluAndDenseGiveTheSameTrajectory) {
    for (Method m : {Method::CvodeBdf, Method::ArkodeImex}) {
        ChainParameters p = damped_chain();
        p.damping = 2.0;
        p.pattern_change_every = 7;  // pattern versions change during the run
        IntegratorOptions o;
        o.method = m;
        o.rtol = 1e-8;
        o.atol_position = o.atol_velocity = o.atol_temperature = 1e-10;
        o.linear_solver = LinearSolver::Dense;
        const RunResult dense = run_chain(p, o);
        o.linear_solver = LinearSolver::Klu;
        const RunResult klu = run_chain(p, o);
        double difference = 0.0;
        for (std::size_t i = 0; i < dense.final_state.size(); ++i)
            difference = std::max(difference, std::abs(dense.final_state[i] - klu.final_state[i]));
        std::printf("%s: |klu - dense| = %.2e, KLU symbolic analyses %lld, pattern changes %lld, "
                    "jacobian setups %lld\n",
                    to_string(m).c_str(), difference, static_cast<long long>(klu.stats.klu_symbolic_analyses),
                    static_cast<long long>(klu.stats.neighbor_rebuilds),
                    static_cast<long long>(klu.stats.jacobian_setups));
        EXPECT_LT(difference, 1e-6);
        EXPECT_GE(klu.stats.klu_symbolic_analyses, 2);
        // One analysis at the start plus at most one per pattern change, never one per setup.
        EXPECT_LE(klu.stats.klu_symbolic_analyses, klu.stats.neighbor_rebuilds + 1);
        EXPECT_LE(klu.stats.klu_symbolic_analyses, klu.stats.jacobian_setups);
        EXPECT_EQ(dense.stats.klu_symbolic_analyses, 0);
    }
}

TEST(ChainLinearSolvers, PreconditionedGmresNeedsFewerIterations) {
    for (Method m : {Method::CvodeBdf, Method::ArkodeImex}) {
        ChainParameters p = damped_chain();
        p.particles = 8;
        p.damping = 50.0;  // stiff v-v block: unpreconditioned Krylov struggles
        p.conductance = 20.0;
        IntegratorOptions o;
        o.method = m;
        o.linear_solver = LinearSolver::Gmres;
        o.rtol = 1e-6;
        o.atol_position = o.atol_velocity = o.atol_temperature = 1e-8;
        o.use_preconditioner = true;
        const RunResult with = run_chain(p, o, 2.0, 4);
        o.use_preconditioner = false;
        const RunResult without = run_chain(p, o, 2.0, 4);
        std::printf("%s gmres linear iterations: preconditioned %lld (%lld steps), unpreconditioned %lld "
                    "(%lld steps)\n",
                    to_string(m).c_str(), static_cast<long long>(with.stats.linear_iterations),
                    static_cast<long long>(with.stats.steps), static_cast<long long>(without.stats.linear_iterations),
                    static_cast<long long>(without.stats.steps));
        EXPECT_LT(with.stats.linear_iterations, without.stats.linear_iterations);
        EXPECT_GT(with.stats.preconditioner_setups, 0);
        EXPECT_EQ(without.stats.preconditioner_setups, 0);
        EXPECT_LT(with.max_state_error, 1e-3);
    }
}

TEST(Stiffness, ImplicitMethodsTakeFarFewerStepsThanStableVerlet) {
    ChainParameters p;
    p.particles = 4;
    p.damping = 2000.0;  // damping rate ~ 7000: explicit steps of ~3e-4 against periods of ~2*pi
    OscillatorChain probe(p);
    const double rate = probe.damping_rate();
    const double stable_dt = 2.0 / rate;  // Heun-type limit of verlet's dissipative kick
    const double time_scale = 2.0 * M_PI / std::sqrt(p.spring / p.mass);
    ASSERT_GE(time_scale / stable_dt, 1000.0);
    const double t_end = 20.0;

    IntegratorOptions verlet;
    verlet.method = Method::Verlet;
    verlet.dt = 0.95 * stable_dt;
    verlet.max_steps = 10000000;
    const RunResult explicit_run = run_chain(p, verlet, t_end, 2);
    EXPECT_TRUE(std::isfinite(explicit_run.final_mechanical));
    EXPECT_LT(explicit_run.final_mechanical, explicit_run.initial_mechanical) << "verlet must be stable here";

    for (Method m : {Method::CvodeBdf, Method::ArkodeImex}) {
        IntegratorOptions o;
        o.method = m;
        o.rtol = 1e-5;
        o.atol_position = o.atol_velocity = o.atol_temperature = 1e-7;
        const RunResult implicit_run = run_chain(p, o, t_end, 2);
        std::printf("stiff chain (damping rate %.0f): %s %lld steps, verlet %lld steps at dt %.2e\n", rate,
                    to_string(m).c_str(), static_cast<long long>(implicit_run.stats.steps),
                    static_cast<long long>(explicit_run.stats.steps), verlet.dt);
        EXPECT_LE(100 * implicit_run.stats.steps, explicit_run.stats.steps);
        EXPECT_LT(implicit_run.max_state_error, 1e-3);
        EXPECT_LT(implicit_run.max_energy_drift, 1e-4);
    }
}

TEST(ArkodeImex, LinearImplicitPartNeedsOneNewtonIterationPerStage) {
    ChainParameters p;
    p.conductance = 5.0;  // no damping: the implicit part (conduction) is linear in y
    IntegratorOptions o;
    o.method = Method::ArkodeImex;
    o.rtol = 1e-8;
    o.atol_position = o.atol_velocity = o.atol_temperature = 1e-10;
    const RunResult nonlinear = run_chain(p, o);
    o.implicit_is_linear = true;
    const RunResult linear = run_chain(p, o);
    std::printf("arkode-imex conduction only: newton iterations %lld (general) vs %lld (linear), steps %lld vs %lld\n",
                static_cast<long long>(nonlinear.stats.newton_iterations),
                static_cast<long long>(linear.stats.newton_iterations), static_cast<long long>(nonlinear.stats.steps),
                static_cast<long long>(linear.stats.steps));
    EXPECT_LT(linear.stats.newton_iterations, nonlinear.stats.newton_iterations);
    EXPECT_LT(linear.max_state_error, 1e-6);
    EXPECT_LT(linear.max_energy_drift, 1e-7);
}

TEST(ArkodeErk, FixedStepShowsFourthOrder) {
    ChainParameters p = damped_chain();
    auto error_at = [&](double dt) {
        IntegratorOptions o;
        o.method = Method::ArkodeErk;
        o.dt = dt;
        return run_chain(p, o, 2.0, 2).max_state_error;
    };
    const double coarse = error_at(0.1), fine = error_at(0.05);
    std::printf("arkode-erk fixed step: error %.3e at dt 0.1, %.3e at dt 0.05, ratio %.2f\n", coarse, fine,
                coarse / fine);
    EXPECT_GT(coarse / fine, 12.0);
    EXPECT_LT(coarse / fine, 20.0);
}

TEST(Integrator, CreateRejectsBadInput) {
    OscillatorChain chain(damped_chain());
    std::vector<double> y0 = chain.initial_state();
    IntegratorOptions o;
    EXPECT_THROW(Integrator::create(chain, o, 0.0, nullptr), Error);
    y0[3] = std::nan("");
    EXPECT_THROW(Integrator::create(chain, o, 0.0, y0.data()), Error);
    y0 = chain.initial_state();
    auto integrator = Integrator::create(chain, o, 0.0, y0.data());
    integrator->advance_to(1.0);
    EXPECT_THROW(integrator->advance_to(0.5), Error);
    EXPECT_EQ(integrator->description(), "cvode-bdf + dense");
}

TEST(Integrator, AutomaticLinearSolverFollowsTheSize) {
    ChainParameters p = damped_chain();
    p.particles = 30;  // 150 unknowns: sparse pays off
    OscillatorChain large(p);
    const std::vector<double> y0 = large.initial_state();
    IntegratorOptions o;
    EXPECT_EQ(Integrator::create(large, o, 0.0, y0.data())->description(), "cvode-bdf + klu");
    o.method = Method::ArkodeImex;
    EXPECT_EQ(Integrator::create(large, o, 0.0, y0.data())->description(), "arkode-imex + klu");
    o.method = Method::CvodeAdams;
    EXPECT_EQ(Integrator::create(large, o, 0.0, y0.data())->description(), "cvode-adams + fixed-point");
    o.linear_solver = LinearSolver::Gmres;
    EXPECT_EQ(Integrator::create(large, o, 0.0, y0.data())->description(), "cvode-adams + gmres (right-preconditioned)");
}

}  // namespace
}  // namespace mesotherm
