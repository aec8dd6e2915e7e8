// Faults at the integrator and run level, without files: a stop flag raised in the middle of
// a slow evaluation, a NaN, a Jacobian entry outside its pattern (unrecoverable, not
// retried), and the blow-up detector's checks.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include <gtest/gtest.h>

#include "run/blow_up_detector.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/integrator.hpp"
#include "mesotherm/lattice.hpp"
#include "mesotherm/simulation.hpp"
#include "support/configurations.hpp"

namespace {

using namespace mesotherm;

/// One particle in 2D on a spring (x'' = -x), T' = 0, with injectable faults.
class Oscillator final : public OdeProblem {
public:
    double nan_after = std::numeric_limits<double>::infinity();  ///< f is NaN for t > this
    std::chrono::milliseconds evaluation_time{0};                ///< each rhs call sleeps this long
    bool entry_outside_pattern = false;  ///< later Jacobians move an entry without a new version
    bool pattern_without_diagonal = false;  ///< offers jacobian_pattern() (the direct path) lacking diagonals
    /// When set: the first evaluation after raise_after_steps accepted steps raises this flag
    /// (the stop arrives while that evaluation runs) and records its number in raised_by.
    std::atomic<bool>* raise_during_evaluation = nullptr;
    int raise_after_steps = 0;
    std::atomic<int> evaluations{0};
    std::atomic<int> accepted_steps{0};
    int raised_by = 0;  ///< the evaluation (1-based) that raised the flag, 0 before

    StateLayout layout() const override { return {2, 1}; }
    void rhs(double t, const double* y, double* ydot, RhsPart) override {
        ++evaluations;
        if (raise_during_evaluation != nullptr && raised_by == 0 && accepted_steps >= raise_after_steps) {
            raised_by = evaluations;
            raise_during_evaluation->store(true);
        }
        if (evaluation_time.count() > 0) std::this_thread::sleep_for(evaluation_time);
        ydot[0] = y[2];
        ydot[1] = y[3];
        ydot[2] = -y[0];
        ydot[3] = -y[1];
        ydot[4] = 0.0;
        if (t > nan_after) ydot[2] = std::nan("");
    }
    void jacobian(double, const double*, RhsPart, CsrMatrix& jac) override {
        jac.rows = jac.cols = 5;
        // x' = v: (0,2), (1,3); v' = -x: (2,0), (3,1); row 4 empty.
        jac.row_start = {0, 1, 2, 3, 4, 4};
        jac.col_index = {2, 3, 0, 1};
        jac.values = {1.0, 1.0, -1.0, -1.0};
        if (entry_outside_pattern && ++jacobians > 1) jac.col_index[0] = 4;  // same count, same version
    }
    void jacobian_times_vector(double, const double*, const double* v, double* jv, RhsPart) override {
        jv[0] = v[2];
        jv[1] = v[3];
        jv[2] = -v[0];
        jv[3] = -v[1];
        jv[4] = 0.0;
    }
    std::int64_t pattern_version() const override { return 0; }
    const CsrMatrix* jacobian_pattern() override {
        if (!pattern_without_diagonal) return nullptr;
        jacobian(0.0, nullptr, RhsPart::Full, offered_);
        return &offered_;
    }
    void jacobian_values(double, const double*, RhsPart, double* values) override {
        std::copy(offered_.values.begin(), offered_.values.end(), values);
    }
    void preconditioner_setup(double, const double*, double, RhsPart) override {}
    void preconditioner_solve(const double* r, double* z) override { std::copy(r, r + 5, z); }
    void step_accepted(double, const double*) override { ++accepted_steps; }
    double energy(double, const double* y) override {
        return 0.5 * (y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[3] * y[3]);
    }

private:
    int jacobians = 0;
    CsrMatrix offered_;
};

const double start[5] = {1.0, 0.0, 0.0, 1.0, 0.5};

IntegratorOptions options_for(Method method, LinearSolver solver = LinearSolver::Automatic) {
    IntegratorOptions o;
    o.method = method;
    o.linear_solver = solver;
    if (method == Method::Verlet || method == Method::ArkodeErk) o.linear_solver = LinearSolver::Automatic;
    if (method == Method::Verlet) o.dt = 1e-3;
    return o;
}

class StopFlag : public ::testing::TestWithParam<Method> {};

TEST_P(StopFlag, StopsWithinOneSlowEvaluationAtTheLastCompletedStep) {
    Oscillator problem;
    problem.evaluation_time = std::chrono::milliseconds(20);
    auto integrator = Integrator::create(problem, options_for(GetParam()), 0.0, start);
    std::atomic<bool> stop{false};
    integrator->set_stop_flag(&stop);
    // The stop arrives during the first evaluation after 3 accepted steps: no clock involved (a
    // timer raising it after 300 ms needed the first steps done by then, a 100 ms margin).
    problem.raise_during_evaluation = &stop;
    problem.raise_after_steps = 3;
    try {
        integrator->advance_to(50.0);  // many minutes of 20 ms evaluations
        ADD_FAILURE() << "advance_to returned without the stop";
    } catch (const StopRequested& stopped) {
        EXPECT_NE(std::string(stopped.what()).find("stopped on request at t ="), std::string::npos) << stopped.what();
    }
    ASSERT_GT(problem.raised_by, 0);
    EXPECT_EQ(problem.evaluations.load(), problem.raised_by) << "no evaluation starts after the stop";
    EXPECT_GT(integrator->time(), 0.0);
    EXPECT_TRUE(std::isfinite(integrator->state()[0]));
    // The state is a completed step: energy of the undamped oscillator is conserved to the
    // integrator's accuracy (a half-done stage would not be).
    EXPECT_NEAR(problem.energy(0.0, integrator->state()), 1.0, 1e-3);
    // With the flag down again the integration continues.
    stop.store(false);
    problem.evaluation_time = std::chrono::milliseconds(0);
    EXPECT_NO_THROW(integrator->advance_to(integrator->time() + 0.01));
}

INSTANTIATE_TEST_SUITE_P(EveryBackEnd, StopFlag,
                         ::testing::Values(Method::CvodeBdf, Method::CvodeAdams, Method::ArkodeErk, Method::ArkodeDirk,
                                           Method::Verlet),
                         [](const auto& info) {
                             std::string name = to_string(info.param);
                             name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                             return name;
                         });

TEST(StopFlag, RaisedMidEvaluationReturnsAfterThatEvaluation) {
    Oscillator problem;
    problem.evaluation_time = std::chrono::milliseconds(20);
    auto integrator = Integrator::create(problem, options_for(Method::CvodeBdf, LinearSolver::Dense), 0.0, start);
    std::atomic<bool> stop{false};
    integrator->set_stop_flag(&stop);
    const int before = problem.evaluations.load();
    // Raised by the first evaluation of the run itself, while it runs (a timer at 100 ms into a
    // 200 ms evaluation could fire too early or, on a loaded machine, too late).
    problem.raise_during_evaluation = &stop;
    EXPECT_THROW(integrator->advance_to(50.0), StopRequested);
    // The evaluation under way finishes; no further one starts.
    EXPECT_EQ(problem.raised_by, before + 1);
    EXPECT_EQ(problem.evaluations.load() - before, 1);
    EXPECT_EQ(integrator->time(), 0.0);
}

TEST(Faults, NanInTheRightHandSideIsANamedErrorAtTheLastGoodStep) {
    for (Method method : {Method::CvodeBdf, Method::ArkodeErk, Method::Verlet}) {
        Oscillator problem;
        problem.nan_after = 0.5;
        auto integrator = Integrator::create(problem, options_for(method, LinearSolver::Dense), 0.0, start);
        try {
            integrator->advance_to(2.0);
            ADD_FAILURE() << to_string(method) << ": a NaN went unnoticed";
        } catch (const StopRequested&) {
            ADD_FAILURE() << "not a stop";
        } catch (const Error& error) {
            const std::string what = error.what();
            EXPECT_NE(what.find("not finite"), std::string::npos) << what;
            EXPECT_NE(what.find("t ="), std::string::npos) << what;
        }
        EXPECT_LE(integrator->time(), 0.5 + 1e-3) << to_string(method);
        for (int i = 0; i < 5; ++i) EXPECT_TRUE(std::isfinite(integrator->state()[i])) << to_string(method);
    }
}

TEST(Faults, JacobianEntryOutsideItsPatternIsUnrecoverableAndNotRetried) {
    Oscillator problem;
    problem.entry_outside_pattern = true;
    IntegratorOptions o = options_for(Method::CvodeBdf, LinearSolver::Klu);
    o.max_step = 0.01;  // many Jacobian updates before t = 10
    auto integrator = Integrator::create(problem, o, 0.0, start);
    try {
        integrator->advance_to(10.0);
        ADD_FAILURE() << "the pattern violation went unnoticed";
    } catch (const Error& error) {
        const std::string what = error.what();
        EXPECT_NE(what.find("internal error"), std::string::npos) << what;
        EXPECT_NE(what.find("outside the pattern"), std::string::npos) << what;
        // Unrecoverable: SUNDIALS gave up at the first failure instead of retrying with
        // smaller steps (a recoverable failure would have been retried up to 10 times).
        EXPECT_NE(what.find("unrecoverable"), std::string::npos) << what;
        EXPECT_LE(integrator->stats().failed_steps, 1) << what;
    }
}

TEST(Faults, DirectPatternWithoutTheDiagonalIsUnrecoverable) {
    // KLU factorises I - gamma J in the problem's own pattern: it must hold every diagonal.
    Oscillator problem;
    problem.pattern_without_diagonal = true;
    auto integrator = Integrator::create(problem, options_for(Method::CvodeBdf, LinearSolver::Klu), 0.0, start);
    try {
        integrator->advance_to(1.0);
        ADD_FAILURE() << "a pattern without its diagonal went unnoticed";
    } catch (const Error& error) {
        const std::string what = error.what();
        EXPECT_NE(what.find("internal error"), std::string::npos) << what;
        EXPECT_NE(what.find("lacks the diagonal of row 0"), std::string::npos) << what;
        EXPECT_LE(integrator->stats().failed_steps, 1) << what;
    }
}

TEST(Faults, StepCheckThatThrowsEndsTheIntegrationAtThatStep) {
    Oscillator problem;
    auto integrator = Integrator::create(problem, options_for(Method::CvodeBdf, LinearSolver::Dense), 0.0, start);
    int steps = 0;
    integrator->set_step_check([&](double t, const double*) {
        if (++steps == 5) throw Error("blow-up at t = " + std::to_string(t));
    });
    EXPECT_THROW(integrator->advance_to(10.0), Error);
    EXPECT_EQ(steps, 5);
    EXPECT_EQ(integrator->stats().steps, 5);
}

TEST(BlowUpDetector, NamesANonFiniteValueAndAParticleFlownFarOutOfTheBox) {
    const System system = mesotherm::testing::disordered_crystal(mesotherm::testing::small_spec(2, 3, false), 0.0, 1);
    Simulation simulation(system, ModelOptions{}, IntegratorOptions{});
    BlowUpDetector detector(simulation, 7);
    EXPECT_EQ(detector.last_good().step, 7);
    Vector y = Eigen::Map<const Vector>(simulation.state(), simulation.layout().size());
    detector.check(0.1, y.data());
    EXPECT_EQ(detector.last_good().step, 8);
    EXPECT_EQ(detector.last_good().time, 0.1);

    const StateLayout layout = simulation.layout();
    Vector bad = y;
    bad[layout.index(Block::Temperature, 3)] = std::nan("");
    try {
        detector.check(0.2, bad.data());
        ADD_FAILURE() << "NaN not detected";
    } catch (const Error& error) {
        const std::string what = error.what();
        EXPECT_NE(what.find("blow-up at t = 0.2"), std::string::npos) << what;
        EXPECT_NE(what.find("temperature of particle 3 is not finite"), std::string::npos) << what;
        EXPECT_NE(what.find("last good state is at t = 0.1 (step 8)"), std::string::npos) << what;
    }
    const Box& box = simulation.model().system().box();
    bad = y;
    const double far = box.hi[1] + (BlowUpDetector::runaway_box_lengths + 0.1) * box.length(1);
    bad[layout.index(Block::Position, 2, 1)] = far;
    EXPECT_THROW(detector.check(0.3, bad.data()), Error);
    try {
        detector.check(0.3, bad.data());
    } catch (const Error& error) {
        EXPECT_NE(std::string(error.what()).find("particle 2 flew out of the box"), std::string::npos) << error.what();
    }
    // Just inside the margin is still good.
    bad[layout.index(Block::Position, 2, 1)] = box.hi[1] + (BlowUpDetector::runaway_box_lengths - 0.1) * box.length(1);
    EXPECT_NO_THROW(detector.check(0.4, bad.data()));
    EXPECT_EQ(detector.last_good().time, 0.4);
}

}  // namespace
