// Energy budget: the snapshot, the accumulators, and H balance in dissipative and held runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mesotherm/error.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/physics/conduction.hpp"
#include "mesotherm/physics/dissipation.hpp"
#include "mesotherm/physics/energy_budget.hpp"
#include "support/configurations.hpp"

namespace mesotherm {
namespace {

TEST(EnergyBudget, SnapshotSumsKineticPotentialAndThermal) {
    const Vector m = (Vector(2) << 1.0, 3.0).finished();
    Matrix v(2, 2);
    v << 1, 0,
         2, 1;
    const Vector c = (Vector(2) << 2.0, 0.5).finished(), T = (Vector(2) << 1.0, 4.0).finished();
    EnergyAccumulators acc;
    acc.external_work = 0.25;
    const EnergyBudget b = energy_budget(m, v, c, T, -1.5, acc);
    EXPECT_DOUBLE_EQ(b.kinetic, 0.5 * (1.0 * 5.0 + 3.0 * 1.0));
    EXPECT_DOUBLE_EQ(b.thermal, 2.0 + 2.0);
    EXPECT_DOUBLE_EQ(b.total(), 4.0 - 1.5 + 4.0);
    EXPECT_DOUBLE_EQ(b.accumulated.external_work, 0.25);
    EXPECT_THROW(energy_budget(m, v, Vector::Ones(3), T, 0.0, acc), Error);
}

TEST(EnergyBudget, AccumulatorsIntegrateLinearRatesExactly) {
    EnergyAccumulators acc;
    for (int k = 0; k < 10; ++k) {
        const double t0 = 0.1 * k, t1 = 0.1 * (k + 1);
        EnergyRates a{2 * t0, 1.0, -t0, 3.0}, b{2 * t1, 1.0, -t1, 3.0};
        acc.accumulate(a, b, 0.1);
    }
    EXPECT_NEAR(acc.dissipated, 1.0, 1e-14);
    EXPECT_NEAR(acc.into_held, 1.0, 1e-14);
    EXPECT_NEAR(acc.prescribed_work, -0.5, 1e-14);
    EXPECT_NEAR(acc.external_work, 3.0, 1e-14);
}

TEST(EnergyBudget, DissipationTurnsKineticIntoThermalWithoutChangingH) {
    // m dv/dt = F^d, c dT/dt = q (local heating), Heun's method; no potential, unit weights.
    System sys = testing::disordered_crystal(testing::small_spec(2, 5, false), 0.1, 4, 0.0, 0.0, 1.0);
    NeighborList list(2.0, 0.3);
    list.build(sys.box(), sys.positions());
    DissipationParams p;
    p.eta = 0.3;
    p.zeta = 0.5;
    const GradientStencil st = build_gradient_stencil(sys.box(), sys.positions(), list, p, 1.0);
    const int n = sys.size();
    const Vector w = Vector::Ones(n), m = Vector::Ones(n), c = Vector::Constant(n, 1.5);
    Matrix v = sys.velocities();
    Vector T = Vector::Zero(n);
    EnergyAccumulators acc;
    const EnergyBudget start = energy_budget(m, v, c, T, 0.0, acc);
    const double dt = 0.01;
    double kinetic = start.kinetic;
    for (int step = 0; step < 300; ++step) {
        const DissipationEvaluation e0 = evaluate_dissipation(p, HeatingMode::Local, st, v, w);
        const Matrix v1 = v + dt * e0.forces;
        const DissipationEvaluation e1 = evaluate_dissipation(p, HeatingMode::Local, st, v1, w);
        v += 0.5 * dt * (e0.forces + e1.forces);
        T += 0.5 * dt * (e0.heating + e1.heating).cwiseQuotient(c);
        acc.accumulate(EnergyRates{2 * e0.total, 0, 0, 0}, EnergyRates{2 * e1.total, 0, 0, 0}, dt);
        const EnergyBudget now = energy_budget(m, v, c, T, 0.0, acc);
        ASSERT_LE(now.kinetic, kinetic);
        kinetic = now.kinetic;
    }
    const EnergyBudget end = energy_budget(m, v, c, T, 0.0, acc);
    std::printf("    kinetic %.6f -> %.6f, dissipated %.6f, H imbalance %.2e\n", start.kinetic, end.kinetic,
                acc.dissipated, end.imbalance(start));
    EXPECT_GT(acc.dissipated, 0.1 * start.kinetic);
    EXPECT_NEAR(start.kinetic - end.kinetic, acc.dissipated, 1e-3 * acc.dissipated);
    EXPECT_LE(std::abs(end.imbalance(start)), 1e-3 * acc.dissipated);
}

TEST(EnergyBudget, HeatDrawnIntoHeldGroupsClosesTheBalance) {
    System sys = testing::disordered_crystal(testing::small_spec(2, 6, false), 0.1, 8, 0.0, 1.0);
    HeatParams hp;
    hp.conductivity = 0.5;
    NeighborList list(hp.radius, 0.1);
    list.build(sys.box(), sys.positions());
    const int n = sys.size();
    std::vector<bool> held(n, false);
    for (int i = 0; i < n; ++i) held[i] = sys.positions()(0, i) < sys.positions().row(0).mean();
    Vector T = sys.temperatures();
    const Vector m = Vector::Ones(n), c = Vector::Constant(n, hp.capacity);
    const Matrix v = Matrix::Zero(2, n);
    EnergyAccumulators acc;
    const EnergyBudget start = energy_budget(m, v, c, T, 0.0, acc);
    const double dt = 0.05;
    for (int step = 0; step < 100; ++step) {
        const ConductionResult r = conduct(hp, 1.0, sys.box(), sys.positions(), T, list, held);
        for (int i = 0; i < n; ++i)
            if (!held[i]) T[i] += dt * r.heat[i] / c[i];
        const EnergyRates rates{0, r.into_held, 0, 0};
        acc.accumulate(rates, rates, dt);  // explicit Euler: the left-point rule is exact here
    }
    const EnergyBudget end = energy_budget(m, v, c, T, 0.0, acc);
    EXPECT_GT(std::abs(acc.into_held), 0.1);
    EXPECT_LE(std::abs(end.imbalance(start)), 1e-12 * start.thermal);
}

}  // namespace
}  // namespace mesotherm
