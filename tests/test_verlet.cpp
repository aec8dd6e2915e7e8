// The fixed-step velocity Verlet baseline and its two treatments of velocity-dependent forces:
// order of convergence against the exact solution of a damped, heated chain, the same bits as
// classic Verlet without dissipation, accuracy at equal cost, bounded energy error, the
// stability limit of the dissipative kick (theory and measured), and the step bookkeeping.
// The tables these tests print are in docs/theory.md (Part III, "Velocity Verlet").

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mesotherm/error.hpp"
#include "mesotherm/integrator.hpp"
#include "problems/oscillator_chain.hpp"

namespace mesotherm {
namespace {

using testing::ChainParameters;
using testing::OscillatorChain;

/// A Verlet scheme under test.
struct Scheme {
    VerletScheme scheme = VerletScheme::PredictorCorrector;
    double lambda = 0.5;
    /// Evaluations of f per step on dissipative dynamics.
    int evaluations_per_step() const { return scheme == VerletScheme::PredictorCorrector ? 2 : 1; }
    std::string name() const {
        if (scheme == VerletScheme::PredictorCorrector) return "predictor-corrector";
        char text[64];
        std::snprintf(text, sizeof text, "groot-warren lambda %.2f", lambda);
        return text;
    }
    /// Largest stable dt * |eig J_vv| of the dissipative kick alone (docs/theory.md).
    double damping_limit() const {
        if (scheme == VerletScheme::PredictorCorrector) return 2.0;
        return std::min(1.0 / lambda, 1.0 / std::abs(lambda - 0.5));
    }
};

const Scheme predictor_corrector{};
Scheme groot_warren(double lambda) { return Scheme{VerletScheme::GrootWarren, lambda}; }

IntegratorOptions verlet_with(double dt, const Scheme& scheme = predictor_corrector) {
    IntegratorOptions o;
    o.method = Method::Verlet;
    o.dt = dt;
    o.max_steps = 10000000;
    o.verlet_scheme = scheme.scheme;
    o.verlet_lambda = scheme.lambda;
    return o;
}

/// Max error of x, v (and of the total heat) against the exact solution at t_end.
struct Errors {
    double state = 0.0;
    double heat = 0.0;
    std::int64_t evaluations = 0;
};

Errors errors_at(const ChainParameters& p, double dt, double t_end, const Scheme& scheme = predictor_corrector) {
    OscillatorChain chain(p);
    const std::vector<double> y0 = chain.initial_state();
    const double h0 = chain.energy(0.0, y0.data());
    auto integrator = Integrator::create(chain, verlet_with(dt, scheme), 0.0, y0.data());
    integrator->advance_to(t_end);
    const std::vector<double> exact = chain.exact_mechanics(t_end, y0);
    Errors e;
    const auto mechanical = chain.layout().offset(Block::Temperature);
    for (std::int64_t i = 0; i < mechanical; ++i)
        e.state = std::max(e.state, std::abs(integrator->state()[i] - exact[i]));
    e.heat = std::abs(chain.heat(integrator->state()) - (h0 - chain.mechanical_energy(exact.data())));
    e.evaluations = integrator->stats().rhs_evaluations;
    return e;
}

ChainParameters damped_heated_chain() {
    ChainParameters p;
    p.damping = 0.4;
    p.conductance = 0.5;
    return p;
}

TEST(Verlet, SecondOrderWithoutDamping) {
    ChainParameters p;
    const Errors coarse = errors_at(p, 0.02, 3.0), fine = errors_at(p, 0.01, 3.0);
    std::printf("verlet undamped: error %.3e (dt 0.02) %.3e (dt 0.01) ratio %.3f\n", coarse.state, fine.state,
                coarse.state / fine.state);
    EXPECT_NEAR(coarse.state / fine.state, 4.0, 0.3);
}

TEST(Verlet, SecondOrderWithDampingAndHeating) {
    const ChainParameters p = damped_heated_chain();
    const Errors coarse = errors_at(p, 0.02, 3.0), fine = errors_at(p, 0.01, 3.0);
    std::printf("verlet damped: error %.3e / %.3e ratio %.3f; heat error %.3e / %.3e ratio %.3f\n", coarse.state,
                fine.state, coarse.state / fine.state, coarse.heat, fine.heat, coarse.heat / fine.heat);
    EXPECT_NEAR(coarse.state / fine.state, 4.0, 0.4);
    EXPECT_NEAR(coarse.heat / fine.heat, 4.0, 0.6);
}

TEST(VerletGrootWarren, IsClassicVerletBitForBitWithoutDissipation) {
    // Undamped, not conducting: accelerations depend on x alone, so the predicted velocity
    // does not matter and every lambda gives the predictor-corrector's bits, with one
    // evaluation per step instead of two (the chain does not declare conservative_dynamics()).
    ChainParameters p;
    OscillatorChain reference_chain(p);
    const std::vector<double> y0 = reference_chain.initial_state();
    auto reference = Integrator::create(reference_chain, verlet_with(0.02), 0.0, y0.data());
    reference->advance_to(3.0);
    for (double lambda : {0.0, 0.5, 0.65, 1.0}) {
        OscillatorChain chain(p);
        auto integrator = Integrator::create(chain, verlet_with(0.02, groot_warren(lambda)), 0.0, y0.data());
        integrator->advance_to(3.0);
        EXPECT_EQ(std::memcmp(integrator->state(), reference->state(), sizeof(double) * y0.size()), 0)
            << "lambda " << lambda;
        EXPECT_EQ(integrator->stats().rhs_evaluations, 1 + integrator->stats().steps);
        EXPECT_EQ(reference->stats().rhs_evaluations, 1 + 2 * reference->stats().steps);
    }
}

TEST(VerletGrootWarren, LambdaOneIsSecondOrderWithDampingAndHeating) {
    const ChainParameters p = damped_heated_chain();
    const Scheme scheme = groot_warren(1.0);
    const Errors coarse = errors_at(p, 0.02, 3.0, scheme), fine = errors_at(p, 0.01, 3.0, scheme);
    std::printf("groot-warren lambda 1: error %.3e / %.3e ratio %.3f; heat error %.3e / %.3e ratio %.3f\n",
                coarse.state, fine.state, coarse.state / fine.state, coarse.heat, fine.heat, coarse.heat / fine.heat);
    EXPECT_NEAR(coarse.state / fine.state, 4.0, 0.4);
    EXPECT_NEAR(coarse.heat / fine.heat, 4.0, 0.6);
}

TEST(VerletGrootWarren, OtherLambdasAreFirstOrderWithDamping) {
    // The force of the next step is taken at v~ = v + lambda h a, which misses v_new by
    // (lambda - 1) h a: an O(h) error in every force, so the scheme is first order.
    const ChainParameters p = damped_heated_chain();
    for (double lambda : {0.25, 0.5, 0.65}) {
        const Scheme scheme = groot_warren(lambda);
        const Errors coarse = errors_at(p, 0.02, 3.0, scheme), fine = errors_at(p, 0.01, 3.0, scheme);
        std::printf("groot-warren lambda %.2f: error %.3e / %.3e ratio %.3f; heat error %.3e / %.3e ratio %.3f\n",
                    lambda, coarse.state, fine.state, coarse.state / fine.state, coarse.heat, fine.heat,
                    coarse.heat / fine.heat);
        EXPECT_NEAR(coarse.state / fine.state, 2.0, 0.2) << "lambda " << lambda;
        EXPECT_NEAR(coarse.heat / fine.heat, 2.0, 0.3) << "lambda " << lambda;
    }
}

TEST(VerletGrootWarren, LambdaOneIsMoreAccurateThanThePredictorCorrectorAtEqualCost) {
    // Equal cost = equal evaluations of f: groot-warren at half the predictor-corrector's step.
    // Prints the accuracy table of docs/theory.md ("Velocity Verlet").
    const ChainParameters p = damped_heated_chain();
    std::printf("| scheme | evaluations / step | error at dt 0.04 | dt 0.02 | dt 0.01 | order | heat error at dt 0.01 "
                "| heat order |\n|---|---|---|---|---|---|---|---|\n");
    for (const Scheme& scheme : {predictor_corrector, groot_warren(1.0), groot_warren(0.65), groot_warren(0.5),
                                 groot_warren(0.25)}) {
        const Errors a = errors_at(p, 0.04, 3.0, scheme), b = errors_at(p, 0.02, 3.0, scheme),
                     c = errors_at(p, 0.01, 3.0, scheme);
        std::printf("| %s | %d | %.2e | %.2e | %.2e | %.2f | %.2e | %.2f |\n", scheme.name().c_str(),
                    scheme.evaluations_per_step(), a.state, b.state, c.state, std::log2(b.state / c.state), c.heat,
                    std::log2(b.heat / c.heat));
    }
    const Errors pc = errors_at(p, 0.02, 3.0), gw = errors_at(p, 0.01, 3.0, groot_warren(1.0));
    EXPECT_EQ(pc.evaluations, gw.evaluations);
    EXPECT_LT(gw.state, 0.7 * pc.state);
    EXPECT_LT(gw.heat, 0.8 * pc.heat);
}

TEST(Verlet, EnergyErrorStaysBoundedOverManyPeriods) {
    ChainParameters p;
    p.conductance = 0.2;
    for (const Scheme& scheme : {predictor_corrector, groot_warren(0.5), groot_warren(1.0)}) {
        OscillatorChain chain(p);
        const std::vector<double> y0 = chain.initial_state();
        const double h0 = chain.energy(0.0, y0.data());
        auto integrator = Integrator::create(chain, verlet_with(0.05, scheme), 0.0, y0.data());
        double early = 0.0, late = 0.0;
        for (int k = 1; k <= 400; ++k) {
            integrator->advance_to(k * 0.5);
            const double drift = std::abs(chain.energy(integrator->time(), integrator->state()) - h0);
            (k <= 40 ? early : late) = std::max(k <= 40 ? early : late, drift);
        }
        std::printf("%s energy error: first 20 time units %.3e, up to 200: %.3e\n", scheme.name().c_str(), early,
                    late);
        EXPECT_LT(late, 1e-2 * h0) << scheme.name();
        EXPECT_LT(late, 3.0 * early) << scheme.name() << ": a symplectic method must not drift";
    }
}

/// Mechanical energy after 400 steps of @p dt on a strongly damped chain (infinite when the
/// run overflowed into non-finite values).
double final_energy(const ChainParameters& p, const Scheme& scheme, double dt) {
    OscillatorChain chain(p);
    const std::vector<double> y0 = chain.initial_state();
    auto integrator = Integrator::create(chain, verlet_with(dt, scheme), 0.0, y0.data());
    try {
        integrator->advance_to(400 * dt);
    } catch (const Error&) {
        return std::numeric_limits<double>::infinity();
    }
    return chain.mechanical_energy(integrator->state());
}

TEST(Verlet, StabilityLimitOfTheDissipativeKick) {
    // dt |eig J_vv| below 2 (predictor-corrector), min(1/lambda, 1/|lambda - 1/2|) (groot-warren):
    // bounded below 0.9 of it, blown up above 1.1 of it; and the largest stable dt found by
    // bisection (the 400 steps may not grow the energy) lies within 3 % of the theory.
    ChainParameters p;
    p.damping = 200.0;
    OscillatorChain probe(p);
    const double rate = probe.damping_rate();
    const double e0 = probe.mechanical_energy(probe.initial_state().data());
    for (const Scheme& scheme : {predictor_corrector, groot_warren(1.0), groot_warren(0.65), groot_warren(0.5),
                                 groot_warren(0.25)}) {
        const double limit = scheme.damping_limit() / rate;
        EXPECT_LT(final_energy(p, scheme, 0.9 * limit), e0) << scheme.name();
        EXPECT_GT(final_energy(p, scheme, 1.1 * limit), 1e3 * e0) << scheme.name();
        double stable = 0.5 * limit, unstable = 2.0 * limit;
        while (unstable - stable > 1e-3 * limit) {
            const double dt = 0.5 * (stable + unstable);
            (final_energy(p, scheme, dt) < e0 ? stable : unstable) = dt;
        }
        std::printf("%s: dt |eig J_vv| stable up to %.3f measured, %.3f in theory; per evaluation %.3f\n",
                    scheme.name().c_str(), stable * rate, scheme.damping_limit(),
                    stable * rate / scheme.evaluations_per_step());
        EXPECT_NEAR(stable * rate, scheme.damping_limit(), 0.03 * scheme.damping_limit()) << scheme.name();
    }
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

    OscillatorChain other(damped_heated_chain());
    auto one = Integrator::create(other, verlet_with(0.1, groot_warren(0.65)), 0.0, y0.data());
    one->advance_to(1.25);
    EXPECT_EQ(one->time(), 1.25);
    EXPECT_EQ(one->stats().steps, 13);
    EXPECT_EQ(one->stats().rhs_evaluations, 1 + 13);
    EXPECT_EQ(other.accepted_steps(), 13);
    EXPECT_EQ(one->description(), "verlet, groot-warren lambda = 0.65 (dt = 0.1)");
}

TEST(Verlet, NeedsAStepSize) {
    OscillatorChain chain(ChainParameters{});
    const std::vector<double> y0 = chain.initial_state();
    IntegratorOptions o;
    o.method = Method::Verlet;
    EXPECT_THROW(Integrator::create(chain, o, 0.0, y0.data()), Error);
}

TEST(VerletGrootWarren, LambdaLiesInZeroToOne) {
    OscillatorChain chain(ChainParameters{});
    const std::vector<double> y0 = chain.initial_state();
    for (double lambda : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()})
        EXPECT_THROW(Integrator::create(chain, verlet_with(0.1, groot_warren(lambda)), 0.0, y0.data()), Error);
    EXPECT_EQ(parse_verlet_scheme("groot-warren"), VerletScheme::GrootWarren);
    EXPECT_EQ(to_string(VerletScheme::PredictorCorrector), "predictor-corrector");
    EXPECT_THROW(parse_verlet_scheme("gw"), Error);
}

}  // namespace
}  // namespace mesotherm
