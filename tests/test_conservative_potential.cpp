// The mixed conservative potential E(x, T): finite-difference checks of forces, dE/dT and
// every Jacobian block on disordered crystals (2D/3D, free/periodic, all mixing modes, both
// pair forms), momentum conservation, lattice symmetry, and the per-particle energy split.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "mesotherm/error.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/physics/conservative_potential.hpp"
#include "support/configurations.hpp"

namespace mesotherm {
namespace {

/// Dense copy of every block a term reports (small systems only).
class DenseSink : public JacobianSink {
public:
    DenseSink(int dim, int n)
        : dim_(dim), force_x(Matrix::Zero(dim * n, dim * n)), force_T(Matrix::Zero(dim * n, n)),
          grad_x(Matrix::Zero(n, dim * n)), grad_T(Matrix::Zero(n, n)) {}
    void add(Output out, Block var, int i, int j, const double* block) override {
        if (out == Output::Force && var == Block::Position) {
            for (int b = 0; b < dim_; ++b)
                for (int a = 0; a < dim_; ++a) force_x(i * dim_ + a, j * dim_ + b) += block[a + b * dim_];
        } else if (out == Output::Force && var == Block::Temperature) {
            for (int a = 0; a < dim_; ++a) force_T(i * dim_ + a, j) += block[a];
        } else if (out == Output::TemperatureGradient && var == Block::Position) {
            for (int b = 0; b < dim_; ++b) grad_x(i, j * dim_ + b) += block[b];
        } else if (out == Output::TemperatureGradient && var == Block::Temperature) {
            grad_T(i, j) += block[0];
        } else {
            ADD_FAILURE() << "unexpected block";
        }
    }
    int dim_;
    Matrix force_x, force_T, grad_x, grad_T;
};

struct Case {
    int dim;
    bool periodic;
    MixingMode mixing;
    PairForm pair;
    ManyBodyExponents exponents = ManyBodyExponents::Calibrated;
};

std::string name_of(const ::testing::TestParamInfo<Case>& info) {
    const Case& c = info.param;
    const char* mix = c.mixing == MixingMode::Constant ? "Constant" : c.mixing == MixingMode::Linear ? "Linear" : "FirstOrder";
    return std::to_string(c.dim) + "D" + (c.periodic ? "Periodic" : "Free") + mix +
           (c.pair == PairForm::LennardJones ? "LJ" : "Ostermeyer") +
           (c.exponents == ManyBodyExponents::Paper ? "PaperExponents" : "");
}

PotentialParams params_for(const Case& c) {
    PotentialParams p;
    p.pair = c.pair;
    p.mixing = c.mixing;
    p.exponents = c.exponents;
    p.alpha = 0.6;
    p.Tc = 1.0;
    p.Tm = 0.5;
    p.width = 0.3;
    if (c.dim == 3) {  // keeps the periodic 3-cell fcc box legal and the test fast
        p.pair_cutoff = 2.0;
        p.kernel_radius = 1.8;
    }
    return p;
}

double relative_error(const Matrix& approx, const Matrix& exact) {
    const double scale = std::max(exact.cwiseAbs().maxCoeff(), 1e-300);
    return (approx - exact).cwiseAbs().maxCoeff() / scale;
}

class PotentialDerivatives : public ::testing::TestWithParam<Case> {};

TEST_P(PotentialDerivatives, ForcesDEdTAndJacobianMatchFiniteDifferences) {
    const Case c = GetParam();
    const PotentialParams params = params_for(c);
    const ConservativePotential potential(params, c.dim);
    const LatticeSpec spec = testing::small_spec(c.dim, c.dim == 2 ? 6 : 3, c.periodic);
    System system = testing::disordered_crystal(spec, 0.08, 17 + c.dim, 0.0, 1.25);
    const Box& box = system.box();
    const int n = system.size(), D = c.dim;
    NeighborList list(potential.cutoff(), 0.1);
    list.build(box, system.positions());

    Matrix x = system.positions();
    Vector T = system.temperatures();
    const PotentialEvaluation base = potential.evaluate(box, list, x, T);
    DenseSink sink(D, n);
    potential.add_jacobian(box, list, x, T, sink);

    // Momentum conservation and the energy split hold for every configuration.
    EXPECT_LT(base.forces.rowwise().sum().norm(), 1e-11 * base.forces.cwiseAbs().maxCoeff() * n);
    EXPECT_NEAR(base.particle_energy.sum(), base.energy, 1e-12 * std::abs(base.energy) * n);
    EXPECT_NEAR(base.energy_pair + base.energy_many, base.energy, 1e-12 * std::abs(base.energy));

    const double hx = 1e-5, hT = 1e-6;
    Matrix fd_force_x(D * n, D * n), fd_grad_x(n, D * n), fd_force_T(D * n, n), fd_grad_T(n, n);
    Vector fd_dEdx(D * n), fd_dEdT(n);
    // In 3D every third particle is differenced (keeps the suite fast); the other columns are
    // copied from the analytic side, so they drop out of the comparison.
    const int stride = D == 3 ? 3 : 1;
    const Vector force_flat = Eigen::Map<const Vector>(base.forces.data(), D * n);
    for (int k = 0; k < D * n; ++k) {
        if ((k / D) % stride != 0) {
            fd_dEdx[k] = -force_flat[k];
            fd_force_x.col(k) = sink.force_x.col(k);
            fd_grad_x.col(k) = sink.grad_x.col(k);
            continue;
        }
        Matrix xp = x, xm = x;
        xp.data()[k] += hx;
        xm.data()[k] -= hx;
        const PotentialEvaluation p = potential.evaluate(box, list, xp, T), m = potential.evaluate(box, list, xm, T);
        fd_dEdx[k] = (p.energy - m.energy) / (2 * hx);
        const Matrix dF = (p.forces - m.forces) / (2 * hx);
        fd_force_x.col(k) = Eigen::Map<const Vector>(dF.data(), D * n);
        fd_grad_x.col(k) = (p.energy_gradient_T - m.energy_gradient_T) / (2 * hx);
    }
    for (int k = 0; k < n; ++k) {
        if (k % stride != 0) {
            fd_dEdT[k] = base.energy_gradient_T[k];
            fd_force_T.col(k) = sink.force_T.col(k);
            fd_grad_T.col(k) = sink.grad_T.col(k);
            continue;
        }
        Vector Tp = T, Tm = T;
        Tp[k] += hT;
        Tm[k] -= hT;
        const PotentialEvaluation p = potential.evaluate(box, list, x, Tp), m = potential.evaluate(box, list, x, Tm);
        fd_dEdT[k] = (p.energy - m.energy) / (2 * hT);
        const Matrix dF = (p.forces - m.forces) / (2 * hT);
        fd_force_T.col(k) = Eigen::Map<const Vector>(dF.data(), D * n);
        fd_grad_T.col(k) = (p.energy_gradient_T - m.energy_gradient_T) / (2 * hT);
    }
    std::printf("relative errors: F %.1e  dF/dx %.1e  dg/dx %.1e  dE/dT %.1e  dF/dT %.1e  dg/dT %.1e\n",
                relative_error(-fd_dEdx, force_flat), relative_error(sink.force_x, fd_force_x),
                relative_error(sink.grad_x, fd_grad_x), relative_error(fd_dEdT, base.energy_gradient_T),
                relative_error(sink.force_T, fd_force_T), relative_error(sink.grad_T, fd_grad_T));
    EXPECT_LT(relative_error(-fd_dEdx, force_flat), 1e-6) << "forces vs -dE/dx";
    EXPECT_LT(relative_error(sink.force_x, fd_force_x), 1e-6) << "dF/dx";
    EXPECT_LT(relative_error(sink.grad_x, fd_grad_x), 1e-6) << "d(dE/dT)/dx";
    // Symmetry of the Hessian is a separate, exact check of the two-hop assembly.
    EXPECT_LT(relative_error(sink.force_x.transpose(), sink.force_x), 1e-12);
    EXPECT_LT(relative_error(sink.grad_x, -sink.force_T.transpose()), 1e-12);
    // The matrix-free product equals the assembled Jacobian applied to a random direction.
    const Matrix dx = Matrix::Random(D, n);
    const Vector dT = Vector::Random(n);
    Matrix dF;
    Vector dg;
    potential.apply_jacobian(box, list, x, T, dx, dT, dF, dg);
    const Vector dx_flat = Eigen::Map<const Vector>(dx.data(), D * n);
    const Vector dF_assembled = sink.force_x * dx_flat + sink.force_T * dT;
    const Vector dg_assembled = sink.grad_x * dx_flat + sink.grad_T * dT;
    EXPECT_LT(relative_error(Eigen::Map<const Vector>(dF.data(), D * n), dF_assembled), 1e-12) << "Jv forces";
    EXPECT_LT(relative_error(dg, dg_assembled), 1e-12) << "Jv dE/dT";
    const bool depends_on_T = !(c.mixing == MixingMode::Constant && c.pair == PairForm::LennardJones);
    if (depends_on_T) {
        EXPECT_LT(relative_error(fd_dEdT, base.energy_gradient_T), 1e-6) << "dE/dT";
        EXPECT_LT(relative_error(sink.force_T, fd_force_T), 1e-6) << "dF/dT";
        EXPECT_LT(relative_error(sink.grad_T, fd_grad_T), 1e-6) << "d(dE/dT)/dT";
        EXPECT_GT(base.energy_gradient_T.cwiseAbs().maxCoeff(), 1e-3);
    } else {
        EXPECT_EQ(base.energy_gradient_T.cwiseAbs().maxCoeff(), 0.0);
        EXPECT_EQ(sink.force_T.cwiseAbs().maxCoeff(), 0.0);
        EXPECT_LT(fd_dEdT.cwiseAbs().maxCoeff(), 1e-9);
    }
}

std::vector<Case> all_cases() {
    std::vector<Case> cases;
    for (int dim : {2, 3})
        for (bool periodic : {true, false})
            for (MixingMode m : {MixingMode::Constant, MixingMode::Linear, MixingMode::FirstOrder})
                for (PairForm f : {PairForm::LennardJones, PairForm::Ostermeyer}) cases.push_back({dim, periodic, m, f});
    for (int dim : {2, 3})
        cases.push_back({dim, true, MixingMode::Linear, PairForm::Ostermeyer, ManyBodyExponents::Paper});
    return cases;
}

INSTANTIATE_TEST_SUITE_P(AllForms, PotentialDerivatives, ::testing::ValuesIn(all_cases()), name_of);

TEST(ConservativePotential, ForcesOnAPerfectLatticeInteriorVanish) {
    for (int dim : {2, 3}) {
        PotentialParams p;
        p.pair_cutoff = 2.5;  // the interior margin below is the cutoff: keep it wider than 2 R0 - R0
        p.pair = PairForm::Ostermeyer;
        p.mixing = MixingMode::Linear;
        const ConservativePotential potential(p, dim);
        const LatticeSpec spec = testing::small_spec(dim, dim == 2 ? 14 : 6, false);
        const System system = System::from_lattice(spec);
        const Vector T = Vector::Constant(system.size(), 0.4);
        NeighborList list(potential.cutoff(), 0.1);
        list.build(system.box(), system.positions());
        const PotentialEvaluation e = potential.evaluate(system.box(), list, system.positions(), T);
        // Interior: farther than the range from every face of the crystal.
        const Eigen::VectorXd mn = system.positions().rowwise().minCoeff(), mx = system.positions().rowwise().maxCoeff();
        int interior = 0;
        for (int i = 0; i < system.size(); ++i) {
            bool inside = true;
            for (int a = 0; a < dim; ++a)
                inside = inside && system.positions()(a, i) - mn[a] > potential.cutoff() + 0.1 &&
                         mx[a] - system.positions()(a, i) > potential.cutoff() + 0.1;
            if (!inside) continue;
            ++interior;
            EXPECT_LT(e.forces.col(i).norm(), 1e-11) << "particle " << i;
        }
        EXPECT_GT(interior, 0);
        EXPECT_GT(e.forces.cwiseAbs().maxCoeff(), 1e-3);  // surface particles do feel a force
    }
}

TEST(ConservativePotential, PeriodicPerfectLatticeHasReferenceDensityAndNoForce) {
    for (int dim : {2, 3}) {
        PotentialParams p;
        p.mixing = MixingMode::Constant;
        p.alpha = 0.3;
        const ConservativePotential potential(p, dim);
        const System system = System::from_lattice(testing::small_spec(dim, dim == 2 ? 6 : 4, true));
        NeighborList list(potential.cutoff(), 0.2);
        list.build(system.box(), system.positions());
        const Vector T = Vector::Zero(system.size());
        const PotentialEvaluation e = potential.evaluate(system.box(), list, system.positions(), T);
        EXPECT_LT(e.forces.cwiseAbs().maxCoeff(), 1e-11);
        EXPECT_LT((e.density.array() - 1.0).abs().maxCoeff(), 1e-12);
        const int Z = coordination_number(reference_lattice(dim));
        EXPECT_NEAR(e.energy_many_unweighted / system.size(), -0.5 * Z * p.V0, 1e-10);
        EXPECT_NEAR(e.energy_many, 0.7 * e.energy_many_unweighted, 1e-10 * system.size());
        EXPECT_NEAR(e.energy_pair, 0.3 * e.energy_pair_unweighted, 1e-10 * system.size());
    }
}

TEST(ConservativePotential, IsolatedParticlesAreFiniteAndInert) {
    for (int dim : {2, 3}) {
        PotentialParams p;
        p.mixing = MixingMode::Linear;
        const ConservativePotential potential(p, dim);
        Box box;
        box.dim = dim;
        box.lo = Vec3::Zero();
        box.hi = Vec3::Constant(20.0);
        Matrix x = Matrix::Zero(dim, 3);
        x(0, 0) = 1.0;
        x(0, 1) = 10.0;
        x(0, 2) = 10.0 + 0.999 * potential.cutoff();  // a pair barely inside the kernel and pair range
        const Vector T = Vector::Constant(3, 0.5);
        NeighborList list(potential.cutoff(), 0.3);
        list.build(box, x);
        const PotentialEvaluation e = potential.evaluate(box, list, x, T);
        EXPECT_TRUE(e.forces.allFinite());
        EXPECT_TRUE(e.energy_gradient_T.allFinite());
        EXPECT_EQ(e.particle_energy[0], 0.0);
        EXPECT_EQ(e.forces.col(0).norm(), 0.0);
        DenseSink sink(dim, 3);
        potential.add_jacobian(box, list, x, T, sink);
        EXPECT_TRUE(sink.force_x.allFinite());
        EXPECT_TRUE(sink.grad_T.allFinite());
    }
}

TEST(ConservativePotential, RejectsAShortNeighbourListAndMismatchedSizes) {
    const ConservativePotential potential(PotentialParams{}, 2);
    const System system = System::from_lattice(testing::small_spec(2, 6, true));
    NeighborList short_list(1.5, 0.1);
    short_list.build(system.box(), system.positions());
    const Vector T = Vector::Zero(system.size());
    EXPECT_THROW(potential.evaluate(system.box(), short_list, system.positions(), T), Error);
    NeighborList list(potential.cutoff(), 0.1);
    list.build(system.box(), system.positions());
    EXPECT_THROW(potential.evaluate(system.box(), list, system.positions(), Vector::Zero(3)), Error);
    EXPECT_THROW(ConservativePotential(PotentialParams{}, 4), Error);
}

}  // namespace
}  // namespace mesotherm
