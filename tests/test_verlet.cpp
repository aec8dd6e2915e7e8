// The fixed-step velocity Verlet baseline: second order (with and without the dissipative
// force), bounded energy error, its stability limit and its step bookkeeping.

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "mesotherm/error.hpp"
#include "mesotherm/integrator.hpp"
#include "problems/oscillator_chain.hpp"

namespace mesotherm {
namespace {

using testing::ChainParameters;
using testing::OscillatorChain;

IntegratorOptions verlet_with(double dt) {
    IntegratorOptions o;
    o.method = Method::Verlet;
    o.dt = dt;
    o.max_steps = 10000000;
    return o;
}

/// Max error of x, v (and of the total heat) against the exact solution at t_end.
struct Errors {
    double state = 0.0;
    double heat = 0.0;
};

Errors errors_at(const ChainParameters& p, double dt, double t_end) {
    OscillatorChain chain(p);
    const std::vector<double> y0 = chain.initial_state();
    const double h0 = chain.energy(0.0, y0.data());
    auto integrator = Integrator::create(chain, verlet_with(dt), 0.0, y0.data());
    integrator->advance_to(t_end);
    const std::vector<double> exact = chain.exact_mechanics(t_end, y0);
    Errors e;
    const auto mechanical = chain.layout().offset(Block::Temperature);
    for (std::int64_t i = 0; i < mechanical; ++i)
        e.state = std::max(e.state, std::abs(integrator->state()[i] - exact[i]));
    e.heat = std::abs(chain.heat(integrator->state()) - (h0 - chain.mechanical_energy(exact.data())));
    return e;
}

TEST(Verlet, SecondOrderWithoutDamping) {
    ChainParameters p;
    const Errors coarse = errors_at(p, 0.02, 3.0), fine = errors_at(p, 0.01, 3.0);
    std::printf("verlet undamped: error %.3e (dt 0.02) %.3e (dt 0.01) ratio %.3f\n", coarse.state, fine.state,
                coarse.state / fine.state);
    EXPECT_NEAR(coarse.state / fine.state, 4.0, 0.3);
}

TEST(Verlet, SecondOrderWithDampingAndHeating) {
    ChainParameters p;
    p.damping = 0.4;
    p.conductance = 0.5;
    const Errors coarse = errors_at(p, 0.02, 3.0), fine = errors_at(p, 0.01, 3.0);
    std::printf("verlet damped: error %.3e / %.3e ratio %.3f; heat error %.3e / %.3e ratio %.3f\n", coarse.state,
                fine.state, coarse.state / fine.state, coarse.heat, fine.heat, coarse.heat / fine.heat);
    EXPECT_NEAR(coarse.state / fine.state, 4.0, 0.4);
    EXPECT_NEAR(coarse.heat / fine.heat, 4.0, 0.6);
}

TEST(Verlet, EnergyErrorStaysBoundedOverManyPeriods) {
    ChainParameters p;
    p.conductance = 0.2;
    OscillatorChain chain(p);
    const std::vector<double> y0 = chain.initial_state();
    const double h0 = chain.energy(0.0, y0.data());
    auto integrator = Integrator::create(chain, verlet_with(0.05), 0.0, y0.data());
    double early = 0.0, late = 0.0;
    for (int k = 1; k <= 400; ++k) {
        integrator->advance_to(k * 0.5);
        const double drift = std::abs(chain.energy(integrator->time(), integrator->state()) - h0);
        (k <= 40 ? early : late) = std::max(k <= 40 ? early : late, drift);
    }
    std::printf("verlet energy error: first 20 time units %.3e, up to 200: %.3e\n", early, late);
    EXPECT_LT(late, 1e-2 * h0);
    EXPECT_LT(late, 3.0 * early) << "a symplectic method must not drift";
}

TEST(Verlet, StabilityLimitOfTheDissipativeKick) {
    ChainParameters p;
    p.damping = 200.0;
    OscillatorChain probe(p);
    const double limit = 2.0 / probe.damping_rate();
    auto final_energy = [&](double dt) {
        OscillatorChain chain(p);
        const std::vector<double> y0 = chain.initial_state();
        auto integrator = Integrator::create(chain, verlet_with(dt), 0.0, y0.data());
        try {
            integrator->advance_to(400 * dt);
        } catch (const Error&) {
            return std::numeric_limits<double>::infinity();  // overflowed into non-finite values
        }
        return chain.mechanical_energy(integrator->state());
    };
    const double e0 = OscillatorChain(p).mechanical_energy(OscillatorChain(p).initial_state().data());
    EXPECT_LT(final_energy(0.9 * limit), e0);
    EXPECT_GT(final_energy(1.1 * limit), 1e3 * e0);
}

TEST(Verlet, StepsLandExactlyOnOutputTimes) {
    OscillatorChain chain(ChainParameters{});
    const std::vector<double> y0 = chain.initial_state();
    auto integrator = Integrator::create(chain, verlet_with(0.1), 0.0, y0.data());
    integrator->advance_to(1.0);
    EXPECT_EQ(integrator->time(), 1.0);
    EXPECT_EQ(integrator->stats().steps, 10);
    EXPECT_EQ(integrator->stats().rhs_evaluations, 1 + 2 * 10);
    integrator->advance_to(1.25);  // not a multiple of dt: three equal steps of 1/12
    EXPECT_EQ(integrator->time(), 1.25);
    EXPECT_EQ(integrator->stats().steps, 13);
    integrator->step();
    EXPECT_DOUBLE_EQ(integrator->time(), 1.35);
    EXPECT_EQ(chain.accepted_steps(), 14);
    EXPECT_EQ(integrator->description(), "verlet (dt = 0.1)");
}

TEST(Verlet, NeedsAStepSize) {
    OscillatorChain chain(ChainParameters{});
    const std::vector<double> y0 = chain.initial_state();
    IntegratorOptions o;
    o.method = Method::Verlet;
    EXPECT_THROW(Integrator::create(chain, o, 0.0, y0.data()), Error);
}

}  // namespace
}  // namespace mesotherm
