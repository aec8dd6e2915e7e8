// Heat conduction: conservation, monotone relaxation, the discrete heat equation's decay rate,
// held-temperature bookkeeping, the closures, and the exact Jacobian blocks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "mesotherm/error.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/physics/conduction.hpp"
#include "support/configurations.hpp"

namespace mesotherm {
namespace {

HeatParams heat_params(double kappa = 0.8, double radius = 1.5) {
    HeatParams p;
    p.conductivity = kappa;
    p.radius = radius;
    p.capacity = 2.0;
    return p;
}

struct Bath {
    System sys;
    HeatParams params;
    NeighborList list;

    Bath(const System& s, const HeatParams& p) : sys(s), params(p), list(p.radius, 0.1) {
        list.build(sys.box(), sys.positions());
    }
    Vector heat(const Vector& T, const std::vector<bool>& held = {}) const {
        return conduct(params, 1.0, sys.box(), sys.positions(), T, list, held).heat;
    }
};

System disordered(int dim, bool periodic, std::uint64_t seed) {
    return testing::disordered_crystal(testing::small_spec(dim, dim == 2 ? 6 : 3, periodic), 0.1, seed, 0.0, 1.0);
}

struct Case {
    int dim;
    bool periodic;
};

class Conduction : public ::testing::TestWithParam<Case> {};

TEST_P(Conduction, ConservesThermalEnergyToRoundOff) {
    const Bath b(disordered(GetParam().dim, GetParam().periodic, 3), heat_params());
    Vector T = b.sys.temperatures();
    const Vector Q = b.heat(T);
    ASSERT_GT(Q.cwiseAbs().sum(), 0.0);
    EXPECT_LE(std::abs(Q.sum()), 1e-14 * Q.cwiseAbs().sum());
    const double c = b.params.capacity, start = c * T.sum();
    for (int step = 0; step < 200; ++step) T += 0.05 * b.heat(T) / c;
    EXPECT_NEAR(c * T.sum(), start, 1e-12 * start);
}

TEST_P(Conduction, JacobianBlocksMatchFiniteDifferences) {
    Bath b(disordered(GetParam().dim, GetParam().periodic, 5), heat_params(0.8, 1.6));
    const int n = b.sys.size(), dim = b.sys.dim();
    const Vector T = b.sys.temperatures();
    struct Dense : JacobianSink {
        Matrix dT, dx;
        void add(Output out, Block var, int i, int j, const double* block) override {
            ASSERT_EQ(out, Output::Heat);
            ASSERT_NE(var, Block::Velocity);
            if (var == Block::Temperature)
                dT(i, j) += block[0];
            else
                for (int c = 0; c < dx.cols() / dT.cols(); ++c) dx(i, j * (dx.cols() / dT.cols()) + c) += block[c];
        }
    } sink;
    sink.dT = Matrix::Zero(n, n);
    sink.dx = Matrix::Zero(n, n * dim);
    add_conduction_jacobian(b.params, 1.0, b.sys.box(), b.sys.positions(), T, b.list, sink);
    const double h = 1e-6;
    Matrix fd_T(n, n), fd_x(n, n * dim);
    for (int j = 0; j < n; ++j) {
        Vector Tp = T, Tm = T;
        Tp[j] += h;
        Tm[j] -= h;
        fd_T.col(j) = (b.heat(Tp) - b.heat(Tm)) / (2 * h);
        for (int c = 0; c < dim; ++c) {
            const double keep = b.sys.positions()(c, j);
            b.sys.positions()(c, j) = keep + h;
            const Vector plus = b.heat(T);
            b.sys.positions()(c, j) = keep - h;
            const Vector minus = b.heat(T);
            b.sys.positions()(c, j) = keep;
            fd_x.col(j * dim + c) = (plus - minus) / (2 * h);
        }
    }
    const double eT = (sink.dT - fd_T).cwiseAbs().maxCoeff() / fd_T.cwiseAbs().maxCoeff();
    const double ex = (sink.dx - fd_x).cwiseAbs().maxCoeff() / fd_x.cwiseAbs().maxCoeff();
    std::printf("    conduction Jacobian relative error: dQ/dT %.1e, dQ/dx %.1e\n", eT, ex);
    EXPECT_LE(eT, 1e-6);
    EXPECT_LE(ex, 1e-6);
    EXPECT_LE((sink.dT - sink.dT.transpose()).cwiseAbs().maxCoeff(), 1e-15 * sink.dT.cwiseAbs().maxCoeff());
    EXPECT_LE(sink.dT.rowwise().sum().cwiseAbs().maxCoeff(), 1e-14 * sink.dT.cwiseAbs().maxCoeff());
}

const Case kCases[] = {{2, true}, {2, false}, {3, true}, {3, false}};
INSTANTIATE_TEST_SUITE_P(Configurations, Conduction, ::testing::ValuesIn(kCases), [](const auto& info) {
    return std::to_string(info.param.dim) + "D" + (info.param.periodic ? "Periodic" : "Free");
});

TEST(ConductionRelaxation, TwoTemperatureLatticeRelaxesMonotonically) {
    const Bath b(testing::disordered_crystal(testing::small_spec(2, 8, false), 0.08, 9), heat_params());
    const int n = b.sys.size();
    const double middle = 0.5 * (b.sys.positions().row(0).minCoeff() + b.sys.positions().row(0).maxCoeff());
    Vector T(n);
    for (int i = 0; i < n; ++i) T[i] = b.sys.positions()(0, i) < middle ? 1.0 : 0.0;
    const double mean = T.mean(), c = b.params.capacity;
    const double dt = 0.1 * c / (6.0 * b.params.conductivity * 2.0);  // well inside explicit stability
    double spread = (T.array() - mean).square().sum();
    const double initial_spread = spread;
    double hottest = T.maxCoeff(), coldest = T.minCoeff();
    for (int step = 0; step < 2000; ++step) {
        T += dt * b.heat(T) / c;
        const double s = (T.array() - mean).square().sum();
        ASSERT_LT(s, spread) << "step " << step;
        ASSERT_LE(T.maxCoeff(), hottest + 1e-15);
        ASSERT_GE(T.minCoeff(), coldest - 1e-15);
        spread = s;
        hottest = T.maxCoeff();
        coldest = T.minCoeff();
    }
    EXPECT_NEAR(T.mean(), mean, 1e-13);
    EXPECT_LT(spread, 0.05 * initial_spread);
}

TEST(ConductionRelaxation, SinusoidOnPeriodicStripDecaysAtTheDiscreteEigenvalue) {
    // Square lattice, periodic along x, free along y, nearest-neighbour kernel (radius 1.3 < sqrt 2).
    // T = T0 + cos(2 pi x / Lx) is an exact eigenvector, vertical bonds carry no flux, so the
    // 1D discrete heat equation applies: lambda = -(kappa / c) 2 (1 - cos(2 pi / nx)).
    LatticeSpec spec;
    spec.kind = LatticeKind::Square;
    spec.cells = {16, 4, 1};
    spec.boundary = {Boundary::Periodic, Boundary::Free, Boundary::Free};
    const Bath b(System::from_lattice(spec), heat_params(0.7, 1.3));
    const int n = b.sys.size();
    const double q = 2.0 * M_PI / 16.0, kappa = b.params.conductivity, c = b.params.capacity;
    const double lambda = -(kappa / c) * 2.0 * (1.0 - std::cos(q));
    Vector mode(n);
    for (int i = 0; i < n; ++i) mode[i] = std::cos(q * b.sys.positions()(0, i));
    const Vector T0 = Vector::Constant(n, 0.5) + mode;
    EXPECT_LE((b.heat(T0) / c - lambda * mode).cwiseAbs().maxCoeff(), 1e-13);

    const double dt = 0.05;
    const int steps = 400;
    Vector T = T0;
    for (int step = 0; step < steps; ++step) T += dt * b.heat(T) / c;
    const double amplitude = (T.array() - 0.5).matrix().dot(mode) / mode.squaredNorm();
    const double measured_rate = std::log(amplitude) / (steps * dt);
    const double euler_rate = std::log(1.0 + lambda * dt) / dt;
    std::printf("    decay rate: measured %.12f, explicit Euler of the discrete operator %.12f, "
                "continuous-time eigenvalue %.12f\n", measured_rate, euler_rate, lambda);
    EXPECT_NEAR(measured_rate, euler_rate, 1e-10 * std::abs(euler_rate));
    EXPECT_NEAR(measured_rate, lambda, 0.02 * std::abs(lambda));  // O(dt) Euler error only
    EXPECT_LE(((T.array() - 0.5).matrix() - amplitude * mode).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ConductionHeld, InflowIntoHeldGroupsIsTheirNetHeat) {
    const Bath b(disordered(2, false, 13), heat_params());
    const int n = b.sys.size();
    const Vector T = b.sys.temperatures();
    std::vector<bool> half(n, false), all(n, true);
    for (int i = 0; i < n; i += 2) half[i] = true;
    const ConductionResult r = conduct(b.params, 1.0, b.sys.box(), b.sys.positions(), T, b.list, half);
    double free_heat = 0.0, held_heat = 0.0;
    for (int i = 0; i < n; ++i) (half[i] ? held_heat : free_heat) += r.heat[i];
    EXPECT_NEAR(r.into_held, held_heat, 1e-14);
    EXPECT_NEAR(r.into_held, -free_heat, 1e-13);
    EXPECT_GT(std::abs(r.into_held), 1e-3);
    const ConductionResult every = conduct(b.params, 1.0, b.sys.box(), b.sys.positions(), T, b.list, all);
    EXPECT_LE(std::abs(every.into_held), 1e-14 * every.heat.cwiseAbs().sum());
    EXPECT_THROW(conduct(b.params, 1.0, b.sys.box(), b.sys.positions(), T, b.list, std::vector<bool>(3)), Error);
}

TEST(ConductionHeld, IsolatedParticleIsInsulated) {
    Box box;
    box.dim = 2;
    box.lo = Vec3(-10, -10, 0);
    box.hi = Vec3(10, 10, 1);
    Matrix x(2, 3);
    x << 0, 1, 7,
         0, 0, 7;
    NeighborList list(1.5, 0.1);
    list.build(box, x);
    const Vector T = (Vector(3) << 1.0, 0.0, 5.0).finished();
    const Vector Q = conduct(heat_params(), 1.0, box, x, T, list).heat;
    EXPECT_EQ(Q[2], 0.0);
    EXPECT_NEAR(Q[0], -0.8, 1e-15);  // kappa Psi(r0) (T_1 - T_0) with Psi(r0) = 1
    EXPECT_NEAR(Q[1], 0.8, 1e-15);
}

TEST(HeatClosure, EffectiveCapacityAndRates) {
    const Vector c = Vector::Constant(4, 2.0);
    const Vector g = (Vector(4) << 0.5, -1.0, 0.0, 3.0).finished();
    const Vector q = Vector::Constant(4, 1.0), Q = (Vector(4) << 0.0, 1.0, -1.0, 2.0).finished();
    EXPECT_EQ(effective_capacities(HeatClosure::Paper, c, g), c);
    EXPECT_EQ(effective_capacities(HeatClosure::Consistent, c, g), c + g);
    const Vector rates = temperature_rates(HeatClosure::Consistent, c, g, q, Q);
    EXPECT_NEAR(rates[1], 2.0 / 1.0, 1e-15);
    EXPECT_NEAR(rates[3], 3.0 / 5.0, 1e-15);
    EXPECT_EQ(temperature_rates(HeatClosure::Paper, c, g, q, Q), ((q + Q) / 2.0).eval());
    Vector bad = g;
    bad[2] = -2.5;
    try {
        effective_capacities(HeatClosure::Consistent, c, bad);
        FAIL() << "non-positive effective capacity accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("particle 2"), std::string::npos) << e.what();
    }
    EXPECT_NO_THROW(effective_capacities(HeatClosure::Paper, c, bad));
}

TEST(HeatParams, ValidateNamesTheKeyAndParses) {
    HeatParams p;
    p.capacity = 0.0;
    try {
        p.validate();
        FAIL() << "zero capacity accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("capacity"), std::string::npos);
    }
    p = HeatParams{};
    p.radius = 0.9;
    EXPECT_THROW(p.validate(), Error);
    EXPECT_EQ(parse_heating_mode("paper"), HeatingMode::Paper);
    EXPECT_EQ(parse_heat_closure("consistent"), HeatClosure::Consistent);
    EXPECT_THROW(parse_heat_closure("exact"), Error);
    EXPECT_EQ(to_string(HeatingMode::Local), "local");
}

}  // namespace
}  // namespace mesotherm
