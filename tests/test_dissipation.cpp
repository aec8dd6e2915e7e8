// Dissipation function: frame indifference, momentum conservation, Euler's identity, the
// friction matrix, heating, and every exact derivative block against finite differences.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <string>
#include <functional>
#include <random>

#include "mesotherm/error.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/physics/dissipation.hpp"
#include "support/configurations.hpp"

namespace mesotherm {
namespace {

/// A disordered crystal with its neighbour list, stencil and positive random weights.
struct Scene {
    System sys;
    NeighborList list{2.0, 0.05};  // a thin skin lets a 3-cell fcc box be periodic
    DissipationParams params;
    GradientStencil stencil;
    Vector weights;

    Scene(int dim, bool periodic, std::uint64_t seed, const DissipationParams& p = DissipationParams{})
        : sys(testing::disordered_crystal(testing::small_spec(dim, cells(dim), periodic), 0.1,
                                          seed, 0.0, 0.0, 1.0)),
          params(p) {
        params.eta = 0.7;
        params.zeta = 1.9;
        list.build(sys.box(), sys.positions());
        rebuild();
        std::mt19937_64 rng(seed + 1);
        std::uniform_real_distribution<double> u(0.5, 1.5);
        weights.resize(sys.size());
        for (int i = 0; i < sys.size(); ++i) weights[i] = u(rng);
    }
    static int cells(int dim) { return dim == 2 ? 5 : 3; }
    void rebuild() { stencil = build_gradient_stencil(sys.box(), sys.positions(), list, params, 1.0); }
    DissipationEvaluation eval(const Matrix& v, HeatingMode mode = HeatingMode::Local) const {
        return evaluate_dissipation(params, mode, stencil, v, weights);
    }
    int dim() const { return sys.dim(); }
    int n() const { return sys.size(); }
};

/// Collects JacobianSink blocks in dense matrix rows [F (N*D), q (N)] x columns [x, v, T].
class DenseSink : public JacobianSink {
public:
    DenseSink(int dim, int n) : layout{dim, n}, J(Matrix::Zero(n * dim + n, layout.size())) {}
    void add(Output out, Block var, int i, int j, const double* block) override {
        ASSERT_NE(out, Output::TemperatureGradient);
        const int rows = out == Output::Force ? layout.dim : 1;
        const int cols = var == Block::Temperature ? 1 : layout.dim;
        const int row0 = out == Output::Force ? i * layout.dim : layout.particles * layout.dim + i;
        for (int b = 0; b < cols; ++b)
            for (int a = 0; a < rows; ++a) J(row0 + a, layout.index(var, j, b)) += block[a + rows * b];
    }
    StateLayout layout;
    Matrix J;
};

/// Outputs [F^d (N*D), q (N)] as a function of the flat state y = [x, v, T].
using Outputs = std::function<Vector(const Vector& y)>;

Vector state_of(const System& sys) {
    const StateLayout layout{sys.dim(), sys.size()};
    Vector y(layout.size());
    layout.positions(y.data()) = sys.positions();
    layout.velocities(y.data()) = sys.velocities();
    layout.temperatures(y.data()) = sys.temperatures();
    return y;
}

/// Central differences of @p f around @p y, one column per state entry in [first, last).
Matrix finite_differences(const Outputs& f, const Vector& y, std::int64_t first, std::int64_t last, double h) {
    const Vector f0 = f(y);
    Matrix J = Matrix::Zero(f0.size(), y.size());
    for (std::int64_t c = first; c < last; ++c) {
        Vector yp = y, ym = y;
        yp[c] += h;
        ym[c] -= h;
        J.col(c) = (f(yp) - f(ym)) / (2 * h);
    }
    return J;
}

/// max |A - B| / max |B| over the rows and columns of one (output, variable) block.
double block_error(const Matrix& A, const Matrix& B, std::int64_t r0, std::int64_t rn, std::int64_t c0, std::int64_t cn) {
    const double scale = B.block(r0, c0, rn, cn).cwiseAbs().maxCoeff();
    const double diff = (A - B).block(r0, c0, rn, cn).cwiseAbs().maxCoeff();
    return scale > 0 ? diff / scale : diff;
}

Matrix shear_field(const Matrix& x, double speed) {
    Matrix v = Matrix::Zero(x.rows(), x.cols());
    const double height = x.row(1).maxCoeff() - x.row(1).minCoeff();
    v.row(0) = speed * (x.row(1).array() - x.row(1).mean()) / (0.5 * height);
    return v;
}

Matrix rotation_field(const Matrix& x, double speed) {
    const int dim = static_cast<int>(x.rows());
    Matrix omega = Matrix::Zero(dim, dim);
    omega(0, 1) = -1.0;
    omega(1, 0) = 1.0;
    if (dim == 3) {
        omega(0, 2) = 0.4;
        omega(2, 0) = -0.4;
        omega(1, 2) = -0.3;
        omega(2, 1) = 0.3;
    }
    const Vector centre = x.rowwise().mean();
    const Matrix rel = x.colwise() - centre;
    const Matrix v = omega * rel;
    return v * (speed / v.colwise().norm().maxCoeff());
}

struct Case {
    int dim;
    bool periodic;
};

class Dissipation : public ::testing::TestWithParam<Case> {};

TEST_P(Dissipation, RigidMotionDoesNotDissipate) {
    const Scene s(GetParam().dim, GetParam().periodic, 3);
    const double speed = 2.0;
    const DissipationEvaluation shear = s.eval(shear_field(s.sys.positions(), speed));
    ASSERT_GT(shear.total, 0.0);
    const double shear_force = shear.forces.cwiseAbs().maxCoeff();
    std::vector<Matrix> rigid{Matrix(Vector::LinSpaced(s.dim(), speed, -speed * 0.5).replicate(1, s.n()))};
    if (!GetParam().periodic) rigid.push_back(rotation_field(s.sys.positions(), speed));
    for (const Matrix& v : rigid) {
        const DissipationEvaluation e = s.eval(v);
        EXPECT_LE(std::sqrt(std::abs(e.total) / shear.total), 1e-12);
        EXPECT_LE(e.forces.cwiseAbs().maxCoeff(), 1e-12 * shear_force);
        EXPECT_LE(e.heating.cwiseAbs().maxCoeff(), 1e-12 * shear.heating.cwiseAbs().maxCoeff());
    }
}

TEST_P(Dissipation, ConservesMomentumAndAngularMomentum) {
    const Scene s(GetParam().dim, GetParam().periodic, 5);
    const DissipationEvaluation e = s.eval(s.sys.velocities());
    const double scale = e.forces.cwiseAbs().sum();
    ASSERT_GT(scale, 0.0);
    EXPECT_LE(e.forces.rowwise().sum().cwiseAbs().maxCoeff(), 1e-13 * scale);
    if (GetParam().periodic) return;  // torque about an origin needs unwrapped free positions
    const Matrix& x = s.sys.positions();
    Vector torque = Vector::Zero(s.dim() == 2 ? 1 : 3);
    for (int i = 0; i < s.n(); ++i) {
        const Vec3 r = Vec3(x(0, i), x(1, i), s.dim() == 3 ? x(2, i) : 0.0);
        const Vec3 f = Vec3(e.forces(0, i), e.forces(1, i), s.dim() == 3 ? e.forces(2, i) : 0.0);
        const Vec3 t = r.cross(f);
        if (s.dim() == 2) torque[0] += t[2]; else torque += t;
    }
    EXPECT_LE(torque.cwiseAbs().maxCoeff(), 1e-13 * scale * x.cwiseAbs().maxCoeff());
}

TEST_P(Dissipation, VirialOfForcesIsTheSumOfParticleStresses) {
    // sum_s x_k(s) c_s^T = I (the fit is exact on affine fields), hence
    // sum_k x_k F_k^T = -sum_i w_i chi_i sigma_i: the continuum stress, see docs.
    if (GetParam().periodic) GTEST_SKIP() << "needs unwrapped positions";
    const Scene s(GetParam().dim, false, 19);
    const DissipationEvaluation e = s.eval(s.sys.velocities());
    const int dim = s.dim();
    const Matrix virial = s.sys.positions() * e.forces.transpose();
    Matrix stress = Matrix::Zero(dim, dim);
    for (int i = 0; i < s.n(); ++i)
        stress += s.weights[i] * s.stencil.confidence[i] *
                  Eigen::Map<const Eigen::MatrixXd>(e.stress.col(i).data(), dim, dim);
    EXPECT_LE((virial + stress).cwiseAbs().maxCoeff(), 1e-12 * stress.cwiseAbs().maxCoeff());
}

TEST_P(Dissipation, EulerIdentityAndHeatingTotals) {
    const Scene s(GetParam().dim, GetParam().periodic, 7);
    const Matrix& v = s.sys.velocities();
    for (HeatingMode mode : {HeatingMode::Local, HeatingMode::Paper}) {
        const DissipationEvaluation e = s.eval(v, mode);
        ASSERT_GT(e.total, 0.0);
        EXPECT_NEAR(-(v.array() * e.forces.array()).sum(), 2.0 * e.total, 1e-12 * e.total);
        EXPECT_NEAR(e.heating.sum(), 2.0 * e.total, 1e-12 * e.total);
        EXPECT_NEAR(e.per_particle.sum(), e.total, 1e-12 * e.total);
        EXPECT_GE(e.per_particle.minCoeff(), 0.0);
    }
}

TEST_P(Dissipation, ForcesAreMinusTheVelocityGradientOfD) {
    const Scene s(GetParam().dim, GetParam().periodic, 9);
    const Matrix v = s.sys.velocities();
    const DissipationEvaluation e = s.eval(v);
    const double h = 1e-5;
    double worst = 0.0;
    for (int i = 0; i < s.n(); ++i)
        for (int c = 0; c < s.dim(); ++c) {
            Matrix vp = v, vm = v;
            vp(c, i) += h;
            vm(c, i) -= h;
            const double fd = -(s.eval(vp).total - s.eval(vm).total) / (2 * h);
            worst = std::max(worst, std::abs(fd - e.forces(c, i)));
        }
    EXPECT_LE(worst, 1e-7 * e.forces.cwiseAbs().maxCoeff());
}

TEST_P(Dissipation, FrictionMatrixReproducesForcesAndIsSymmetricPositiveSemiDefinite) {
    const Scene s(GetParam().dim, GetParam().periodic, 13);
    const Matrix v = s.sys.velocities();
    const DissipationEvaluation e = s.eval(v);
    const CsrMatrix C = dissipation_matrix(s.params, s.stencil, s.weights);
    ASSERT_EQ(C.rows, std::int64_t(s.n()) * s.dim());
    Vector Cv(C.rows);
    C.multiply(v.data(), Cv.data());
    const Eigen::Map<const Vector> F(e.forces.data(), C.rows);
    EXPECT_LE((Cv + F).cwiseAbs().maxCoeff(), 1e-12 * F.cwiseAbs().maxCoeff());
    Matrix dense = Matrix::Zero(C.rows, C.cols);
    for (std::int64_t r = 0; r < C.rows; ++r) {
        for (std::int64_t k = C.row_start[r]; k < C.row_start[r + 1]; ++k) dense(r, C.col_index[k]) = C.values[k];
        for (std::int64_t k = C.row_start[r] + 1; k < C.row_start[r + 1]; ++k)
            ASSERT_LT(C.col_index[k - 1], C.col_index[k]) << "columns must be sorted";
    }
    const double scale = dense.cwiseAbs().maxCoeff();
    EXPECT_LE((dense - dense.transpose()).cwiseAbs().maxCoeff(), 1e-14 * scale);
    EXPECT_NEAR(0.5 * v.reshaped().dot(dense * v.reshaped()), e.total, 1e-12 * e.total);
    const Eigen::SelfAdjointEigenSolver<Matrix> eig(dense, Eigen::EigenvaluesOnly);
    EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-12 * eig.eigenvalues().maxCoeff());
    // Null space holds at least the D uniform translations (and rotations when free).
    int zero = 0;
    for (Eigen::Index k = 0; k < eig.eigenvalues().size(); ++k)
        zero += std::abs(eig.eigenvalues()[k]) < 1e-10 * eig.eigenvalues().maxCoeff();
    EXPECT_GE(zero, s.dim() + (GetParam().periodic ? 0 : (s.dim() == 2 ? 1 : 3)));
}

TEST_P(Dissipation, LocalHeatingIsGalileanInvariantPaperHeatingIsNot) {
    const Scene s(GetParam().dim, GetParam().periodic, 17);
    const Matrix v = s.sys.velocities();
    Matrix boosted = v;
    boosted.colwise() += Vector::Constant(s.dim(), 3.0);
    const DissipationEvaluation local = s.eval(v, HeatingMode::Local);
    const DissipationEvaluation local_boosted = s.eval(boosted, HeatingMode::Local);
    const DissipationEvaluation paper = s.eval(v, HeatingMode::Paper);
    const DissipationEvaluation paper_boosted = s.eval(boosted, HeatingMode::Paper);
    const double scale = local.heating.cwiseAbs().maxCoeff();
    EXPECT_LE((local.heating - local_boosted.heating).cwiseAbs().maxCoeff(), 1e-12 * scale);
    EXPECT_GT((paper.heating - paper_boosted.heating).cwiseAbs().maxCoeff(), 0.1 * scale);
    EXPECT_NEAR(paper_boosted.heating.sum(), 2.0 * paper.total, 1e-11 * paper.total);
    EXPECT_LT(paper.heating.minCoeff(), 0.0) << "paper heating can be negative for some particle";
}

/// Outputs [F^d, q] at the state y for fixed weights or for weights w(x, T).
Outputs outputs_of(Scene& s, HeatingMode mode, const std::function<Vector(const Vector&)>* weights_of = nullptr) {
    return [&s, mode, weights_of](const Vector& y) {
        const StateLayout layout{s.dim(), s.n()};
        s.sys.positions() = layout.positions(y.data());
        s.rebuild();
        const Vector w = weights_of ? (*weights_of)(y) : s.weights;
        const DissipationEvaluation e =
            evaluate_dissipation(s.params, mode, s.stencil, layout.velocities(y.data()), w);
        Vector out(s.n() * s.dim() + s.n());
        out.head(s.n() * s.dim()) = e.forces.reshaped();
        out.tail(s.n()) = e.heating;
        return out;
    };
}

void expect_blocks_match(const Matrix& J, const Matrix& fd, const StateLayout& layout, bool temperature) {
    const std::int64_t nf = std::int64_t(layout.particles) * layout.dim, nq = layout.particles;
    for (Block var : {Block::Position, Block::Velocity, Block::Temperature}) {
        if (var == Block::Temperature && !temperature) continue;
        const std::int64_t c0 = layout.offset(var), cn = layout.block_size(var);
        const double force = block_error(J, fd, 0, nf, c0, cn), heat = block_error(J, fd, nf, nq, c0, cn);
        std::printf("    relative error vs finite differences, d/d%c: force %.1e, heat %.1e\n",
                    "xvT"[int(var)], force, heat);
        EXPECT_LE(force, 1e-6) << "Force block, variable " << int(var);
        EXPECT_LE(heat, 1e-6) << "Heat block, variable " << int(var);
        EXPECT_GT(fd.block(0, c0, nf, cn).cwiseAbs().maxCoeff(), 0.0) << "block must not be trivially zero";
    }
}

class DissipationJacobian : public ::testing::TestWithParam<std::tuple<Case, HeatingMode>> {};

/// With free surfaces, a wide blending band puts surface particles on the smooth step of chi,
/// so d chi/dx is tested too.
DissipationParams blending_params(bool periodic) {
    DissipationParams p;
    if (!periodic) {
        p.isotropy_floor = 0.55;
        p.isotropy_full = 0.95;
    }
    return p;
}

TEST_P(DissipationJacobian, EveryBlockMatchesFiniteDifferences) {
    const auto [c, mode] = GetParam();
    Scene s(c.dim, c.periodic, 21, blending_params(c.periodic));
    int blending = 0;
    for (int i = 0; i < s.n(); ++i) blending += s.stencil.confidence[i] > 0 && s.stencil.confidence[i] < 1;
    if (!c.periodic) {
        ASSERT_GT(blending, 0);
    }
    const StateLayout layout{s.dim(), s.n()};
    const Vector y = state_of(s.sys);
    DenseSink sink(s.dim(), s.n());
    add_dissipation_jacobian(s.params, mode, s.stencil, s.sys.velocities(), s.weights, sink);
    const Outputs f = outputs_of(s, mode);
    const Matrix fd = finite_differences(f, y, 0, layout.offset(Block::Temperature), 1e-6);
    expect_blocks_match(sink.J, fd, layout, false);
}

TEST_P(DissipationJacobian, WeightChainRuleMatchesFiniteDifferences) {
    const auto [c, mode] = GetParam();
    Scene s(c.dim, c.periodic, 23);
    s.sys.temperatures() = Vector::LinSpaced(s.n(), 0.2, 0.9);
    const StateLayout layout{s.dim(), s.n()};
    // A made-up smooth weight w_i(x, T) = base_i (1 + 0.3 T_i) (1 + 0.1 sum_j Phi(r_ij)).
    const std::function<Vector(const Vector&)> weights_of = [&s, layout](const Vector& y) {
        const auto T = layout.temperatures(y.data());
        Vector w(s.n());
        for (int i = 0; i < s.n(); ++i) {
            double density = 0.0;
            for (std::int64_t e = s.stencil.offsets[i]; e < s.stencil.offsets[i + 1]; ++e) density += s.stencil.weight[e];
            w[i] = s.weights[i] * (1.0 + 0.3 * T[i]) * (1.0 + 0.1 * density);
        }
        return w;
    };
    const Vector y = state_of(s.sys);
    const Outputs f = outputs_of(s, mode, &weights_of);
    const Matrix fd = finite_differences(f, y, 0, layout.size(), 1e-6);
    f(y);  // restores the stencil at y
    const Vector w = weights_of(y);
    const DissipationEvaluation e = evaluate_dissipation(s.params, mode, s.stencil, s.sys.velocities(), w);
    DenseSink sink(s.dim(), s.n());
    add_dissipation_jacobian(s.params, mode, s.stencil, s.sys.velocities(), w, sink);
    for (int i = 0; i < s.n(); ++i) {
        double density = 0.0;
        for (std::int64_t k = s.stencil.offsets[i]; k < s.stencil.offsets[i + 1]; ++k) density += s.stencil.weight[k];
        const double base = s.weights[i] * (1.0 + 0.3 * s.sys.temperatures()[i]);
        const double dT = s.weights[i] * 0.3 * (1.0 + 0.1 * density);
        add_weight_chain_rule(mode, s.stencil, e, s.sys.velocities(), i, Block::Temperature, i, &dT, sink);
        Vec3 self = Vec3::Zero();
        for (std::int64_t k = s.stencil.offsets[i]; k < s.stencil.offsets[i + 1]; ++k) {
            const Vector d = s.stencil.displacement.col(k);
            const Vector dx_j = base * 0.1 * s.stencil.weight_slope[k] * d / d.norm();
            add_weight_chain_rule(mode, s.stencil, e, s.sys.velocities(), i, Block::Position,
                                  s.stencil.neighbors[k], dx_j.data(), sink);
            self.head(s.dim()) -= dx_j;
        }
        add_weight_chain_rule(mode, s.stencil, e, s.sys.velocities(), i, Block::Position, i, self.data(), sink);
    }
    expect_blocks_match(sink.J, fd, layout, true);
}

TEST_P(DissipationJacobian, ProductWithoutBlocksIsTheBlocksTimesTheDirection) {
    // add_dissipation_product contracts the direction before anything is summed; it must equal
    // the blocks applied to (dx, dv), free surfaces on the smooth step of chi included, plus
    // the change of the weights.
    const auto [c, mode] = GetParam();
    Scene s(c.dim, c.periodic, 29, blending_params(c.periodic));
    const StateLayout layout{s.dim(), s.n()};
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Matrix dx(s.dim(), s.n()), dv(s.dim(), s.n());
    Vector dw(s.n()), direction = Vector::Zero(layout.size());
    for (Eigen::Index k = 0; k < dx.size(); ++k) dx.data()[k] = u(rng);
    for (Eigen::Index k = 0; k < dv.size(); ++k) dv.data()[k] = u(rng);
    for (Eigen::Index k = 0; k < dw.size(); ++k) dw[k] = 0.4 * u(rng);  // w + dw stays > 0
    layout.positions(direction.data()) = dx;
    layout.velocities(direction.data()) = dv;
    const Matrix& v = s.sys.velocities();
    const DissipationEvaluation e = evaluate_dissipation(s.params, mode, s.stencil, v, s.weights);
    DenseSink sink(s.dim(), s.n());
    add_dissipation_jacobian(s.params, mode, s.stencil, v, s.weights, sink);
    Vector expected = sink.J * direction;
    const DissipationEvaluation up = evaluate_dissipation(s.params, mode, s.stencil, v, s.weights + dw);
    // F and q are linear in w: F(w + dw) - F(w) is the weight part exactly.
    expected.head(s.n() * s.dim()) += (up.forces - e.forces).reshaped();
    expected.tail(s.n()) += up.heating - e.heating;

    DissipationProductWorkspace work;
    for (int call = 0; call < 2; ++call) {  // a second call reuses the workspace
        Matrix force = Matrix::Zero(s.dim(), s.n());
        Vector heat = Vector::Zero(s.n());
        add_dissipation_product(s.params, mode, s.stencil, v, s.weights, e, dx, dv, dw, work, force, heat);
        const double scale = expected.cwiseAbs().maxCoeff();
        const double force_error = (force.reshaped() - expected.head(s.n() * s.dim())).cwiseAbs().maxCoeff() / scale;
        const double heat_error = (heat - expected.tail(s.n())).cwiseAbs().maxCoeff() / scale;
        EXPECT_LT(force_error, 1e-12) << "call " << call;
        EXPECT_LT(heat_error, 1e-12) << "call " << call;
    }
}

const Case kCases[] = {{2, true}, {2, false}, {3, true}, {3, false}};

std::string case_name(const Case& c) { return std::to_string(c.dim) + "D" + (c.periodic ? "Periodic" : "Free"); }

INSTANTIATE_TEST_SUITE_P(Configurations, Dissipation, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return case_name(info.param); });
INSTANTIATE_TEST_SUITE_P(Configurations, DissipationJacobian,
                         ::testing::Combine(::testing::ValuesIn(kCases),
                                            ::testing::Values(HeatingMode::Local, HeatingMode::Paper)),
                         [](const auto& info) {
                             return case_name(std::get<0>(info.param)) +
                                    (std::get<1>(info.param) == HeatingMode::Local ? "LocalHeating" : "PaperHeating");
                         });

TEST(DissipationSingular, IsolatedAndCollinearParticlesGiveFiniteZeroDissipation) {
    Box box;
    box.dim = 2;
    box.lo = Vec3(-10, -10, 0);
    box.hi = Vec3(10, 10, 1);
    Matrix x(2, 5);
    x << 0, 1, 2, 3, 8,
         0, 0, 0, 0, 8;
    NeighborList list(2.0, 0.3);
    list.build(box, x);
    DissipationParams p;
    const GradientStencil st = build_gradient_stencil(box, x, list, p, 1.0);
    const Matrix v = Matrix::Random(2, 5);
    const DissipationEvaluation e = evaluate_dissipation(p, HeatingMode::Paper, st, v, Vector::Ones(5));
    EXPECT_TRUE(e.forces.allFinite());
    EXPECT_TRUE(e.heating.allFinite());
    EXPECT_EQ(e.total, 0.0);
    const CsrMatrix C = dissipation_matrix(p, st, Vector::Ones(5));
    for (double value : C.values) EXPECT_EQ(value, 0.0);
}

TEST(DissipationWeights, PotentialShareIsAbsoluteUnitIsV0) {
    const Vector shares = (Vector(3) << -1.5, 0.0, 2.0).finished();
    EXPECT_EQ(dissipation_weights(DissipationWeight::PotentialShare, shares, 4.0), shares.cwiseAbs());
    EXPECT_EQ(dissipation_weights(DissipationWeight::Unit, shares, 4.0), Vector::Constant(3, 4.0));
}

TEST(DissipationWeights, NegativeWeightIsRejectedNamingTheParticle) {
    Scene s(2, true, 1);
    s.weights[4] = -1.0;
    try {
        s.eval(s.sys.velocities());
        FAIL() << "negative weight accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("particle 4"), std::string::npos);
    }
}

}  // namespace
}  // namespace mesotherm
