// A stop raised in the middle of an evaluation (a signal during a long rhs at a million
// particles) abandons it before the next term, and the energy of the state the integrator
// stops at comes without a new evaluation: the checkpoint after a stop does not wait.

#include <gtest/gtest.h>

#include <atomic>
#include <memory>

#include "mesotherm/integrator.hpp"
#include "mesotherm/model.hpp"
#include "mesotherm/simulation.hpp"
#include "support/configurations.hpp"

namespace mesotherm {
namespace {

/// A host term that does nothing but count its evaluations and, once armed, raise the stop
/// flag from inside its own evaluation (as a signal handler would).
class ProbeTerm final : public Term {
public:
    explicit ProbeTerm(std::atomic<bool>* raise_on_evaluation = nullptr) : raise_(raise_on_evaluation) {}
    const char* name() const override { return "probe"; }
    TermParts parts() const override {
        TermParts p;
        p.force = SplitPart::Explicit;
        return p;
    }
    void evaluate(const TermState&, TermOutputs&) override {
        ++evaluations;
        if (raise_ != nullptr && armed) raise_->store(true);
    }
    void add_jacobian(const TermState&, JacobianSink&) override {}
    void apply_jacobian(const TermState&, const TermDirection&, TermOutputs&) override {}

    bool armed = false;
    int evaluations = 0;

private:
    std::atomic<bool>* raise_;
};

System viscous_crystal() {
    return testing::disordered_crystal(testing::small_spec(2, 5, true), 0.05, 3, 0.2, 0.4, 0.2);
}

ModelOptions viscous_options() { return testing::viscous_conducting_options(); }

/// The energy of (t, y) from a model that never saw a stop.
EnergyParts fresh_energy(const System& system, const double* y, double t) {
    Model reference(system, viscous_options());
    reference.prepare_state(y);
    return reference.energy_parts(y, t);
}

TEST(StopMidEvaluation, AStopRaisedInsideATermAbandonsTheEvaluationBeforeTheNextTerm) {
    const System system = viscous_crystal();
    Model model(system, viscous_options());
    std::atomic<bool> stop{false};
    auto raiser = std::make_unique<ProbeTerm>(&stop);
    auto after = std::make_unique<ProbeTerm>();
    ProbeTerm& first = *raiser;
    ProbeTerm& second = *after;
    model.add_term(std::move(raiser));
    model.add_term(std::move(after));
    model.set_stop_flag(&stop);
    const Vector y = model.initial_state();
    Vector ydot(y.size());

    model.rhs(0.0, y.data(), ydot.data(), RhsPart::Full);  // not raised: completes
    EXPECT_GE(second.evaluations, 1);

    Vector moved = y;
    moved[0] += 1e-3;
    first.armed = true;
    const int first_before = first.evaluations, second_before = second.evaluations;
    EXPECT_THROW(model.rhs(0.0, moved.data(), ydot.data(), RhsPart::Full), StopRequested);
    EXPECT_EQ(first.evaluations, first_before + 1);
    EXPECT_EQ(second.evaluations, second_before) << "the term after the stop ran anyway";
    CsrMatrix jac;
    EXPECT_THROW(model.jacobian(0.0, moved.data(), RhsPart::Full, jac), StopRequested);

    // The host's own questions still get answers with the flag raised, and the abandoned
    // evaluation left nothing stale behind.
    first.armed = false;
    const EnergyParts energy = model.energy_parts(moved.data(), 0.0);
    EXPECT_EQ(second.evaluations, second_before + 1);
    const EnergyParts expected = fresh_energy(system, moved.data(), 0.0);
    EXPECT_DOUBLE_EQ(energy.potential, expected.potential);
    EXPECT_DOUBLE_EQ(energy.dissipation_rate, expected.dissipation_rate);
    EXPECT_DOUBLE_EQ(energy.kinetic, expected.kinetic);
}

class StopMidStep : public ::testing::TestWithParam<Method> {};

TEST_P(StopMidStep, StopsAtTheLastCompletedStepWhoseEnergyNeedsNoEvaluation) {
    const System system = viscous_crystal();
    IntegratorOptions integrator;
    integrator.method = GetParam();
    if (GetParam() == Method::Verlet) integrator.dt = 2e-3;
    integrator.rtol = 1e-6;
    Simulation sim(system, viscous_options(), integrator);
    std::atomic<bool> stop{false};
    auto raiser = std::make_unique<ProbeTerm>(&stop);
    ProbeTerm& probe = *raiser;
    sim.model().add_term(std::move(raiser));
    const Vector y0 = sim.model().initial_state();
    sim.restart(0.0, y0.data());
    sim.integrator().set_stop_flag(&stop);
    sim.model().set_stop_flag(&stop);
    sim.advance_to(0.02);

    probe.armed = true;  // the next evaluation raises the flag half way
    try {
        sim.advance_to(1.0);
        ADD_FAILURE() << "no stop";
    } catch (const StopRequested& e) {
        EXPECT_NE(std::string(e.what()).find("stopped on request"), std::string::npos) << e.what();
    }
    probe.armed = false;
    const double t = sim.time();
    EXPECT_GE(t, 0.02);
    EXPECT_LT(t, 1.0);
    const Vector y = Eigen::Map<const Vector>(sim.state(), sim.model().layout().size());
    const std::int64_t evaluations = dynamic_cast<const Model&>(sim.model()).counters().evaluations;
    const EnergyParts energy = sim.energy();
    EXPECT_EQ(dynamic_cast<const Model&>(sim.model()).counters().evaluations, evaluations) << "the stopped step's energy was evaluated again";
    const EnergyParts expected = fresh_energy(system, y.data(), t);
    EXPECT_NEAR(energy.potential, expected.potential, 1e-12 * std::abs(expected.potential));
    EXPECT_NEAR(energy.dissipation_rate, expected.dissipation_rate, 1e-12 * std::abs(expected.dissipation_rate));
    EXPECT_DOUBLE_EQ(energy.kinetic, expected.kinetic);
}

INSTANTIATE_TEST_SUITE_P(Integrators, StopMidStep, ::testing::Values(Method::Verlet, Method::CvodeBdf),
                         [](const auto& info) { return info.param == Method::Verlet ? "Verlet" : "CvodeBdf"; });

}  // namespace
}  // namespace mesotherm
