// Least-squares velocity gradient: exact on affine fields, defined (never NaN) on singular fits.
#include <gtest/gtest.h>

#include <cmath>

#include "mesotherm/error.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/physics/velocity_gradient.hpp"
#include "support/configurations.hpp"

namespace mesotherm {
namespace {

struct Fit {
    Box box;
    Matrix x;
    NeighborList list{2.0, 0.3};
    GradientStencil stencil;
};

Fit fit(const Box& box, const Matrix& x, const DissipationParams& params = {}) {
    Fit f{box, x, NeighborList(2.0, 0.3), GradientStencil{}};
    f.list.build(box, x);
    f.stencil = build_gradient_stencil(box, x, f.list, params, 1.0);
    return f;
}

Matrix random_gradient(int dim, unsigned seed) {
    std::srand(seed);
    return Matrix::Random(dim, dim);
}

class AffineRecovery : public ::testing::TestWithParam<int> {};

TEST_P(AffineRecovery, ExactAtInteriorAndSurfaceOfDisorderedCrystal) {
    const int dim = GetParam();
    const System sys = testing::disordered_crystal(testing::small_spec(dim, dim == 2 ? 6 : 3, false), 0.12, 7);
    const Fit f = fit(sys.box(), sys.positions());
    const Matrix L0 = random_gradient(dim, 3);
    const Vector offset = Vector::LinSpaced(dim, 0.3, -0.7);
    Matrix v = L0 * sys.positions();
    v.colwise() += offset;
    const Matrix L = velocity_gradients(f.stencil, v);

    int most = 0;
    for (int i = 0; i < sys.size(); ++i) most = std::max(most, f.stencil.count(i));
    int surface = 0, interior = 0;
    for (int i = 0; i < sys.size(); ++i) {
        ASSERT_GT(f.stencil.confidence[i], 0.0) << "particle " << i << " of a crystal must resolve L";
        const Eigen::Map<const Eigen::MatrixXd> Li(L.col(i).data(), dim, dim);
        EXPECT_LT((Li - L0).norm(), 1e-12 * L0.norm()) << "particle " << i;
        (f.stencil.count(i) < most * 3 / 4 ? surface : interior) += 1;
    }
    EXPECT_GT(surface, 0);
    EXPECT_GT(interior, 0);
}

TEST_P(AffineRecovery, ExactUnderPeriodicMinimumImage) {
    // A uniform velocity gradient is not periodic, but the fit sees only d_ij and v_j - v_i:
    // building v_j - v_i = L0 d_ij across the boundary must give L0 exactly.
    const int dim = GetParam();
    const System sys = testing::disordered_crystal(testing::small_spec(dim, dim == 2 ? 6 : 4, true), 0.1, 11);
    const Fit f = fit(sys.box(), sys.positions());
    const Matrix L0 = random_gradient(dim, 5);
    // Periodic affine field: v_i = L0 x_i with x unwrapped, then test only particles whose
    // stencil does not cross the boundary (images differ by L0 * box edge).
    const Matrix v = L0 * sys.positions();
    const Matrix L = velocity_gradients(f.stencil, v);
    int tested = 0;
    for (int i = 0; i < sys.size(); ++i) {
        bool crosses = false;
        for (std::int64_t e = f.stencil.offsets[i]; e < f.stencil.offsets[i + 1]; ++e) {
            const int j = f.stencil.neighbors[e];
            const Vector raw = sys.positions().col(j) - sys.positions().col(i);
            crosses = crosses || (raw - f.stencil.displacement.col(e)).norm() > 1e-9;
        }
        if (crosses) continue;
        ++tested;
        const Eigen::Map<const Eigen::MatrixXd> Li(L.col(i).data(), dim, dim);
        EXPECT_LT((Li - L0).norm(), 1e-12 * L0.norm()) << "particle " << i;
    }
    EXPECT_GT(tested, 0);
}

INSTANTIATE_TEST_SUITE_P(Dimensions, AffineRecovery, ::testing::Values(2, 3));

TEST(VelocityGradient, PerfectLatticeInteriorIsIsotropic) {
    const System sys = System::from_lattice(testing::small_spec(3, 4, true));
    const Fit f = fit(sys.box(), sys.positions());
    for (int i = 0; i < sys.size(); ++i) {
        EXPECT_NEAR(f.stencil.isotropy[i], 1.0, 1e-12);
        EXPECT_EQ(f.stencil.confidence[i], 1.0);
    }
}

TEST(VelocityGradient, IsolatedParticleAndCollinearNeighboursGetZeroNotNaN) {
    // A line of particles in 2D (collinear neighbours) plus one far away (isolated).
    Box box;
    box.dim = 2;
    box.lo = Vec3(-10, -10, 0);
    box.hi = Vec3(10, 10, 1);
    Matrix x(2, 6);
    x << 0, 1, 2, 3, 4, 9,
         0, 0, 0, 0, 0, 9;
    const Fit f = fit(box, x);
    Matrix v = Matrix::Random(2, 6);
    const Matrix L = velocity_gradients(f.stencil, v);
    EXPECT_TRUE(L.allFinite());
    for (int i = 0; i < 6; ++i) {
        EXPECT_EQ(f.stencil.confidence[i], 0.0) << "particle " << i;
        EXPECT_EQ(L.col(i).norm(), 0.0);
    }
    EXPECT_EQ(f.stencil.count(5), 0);
}

TEST(VelocityGradient, CoplanarNeighboursIn3DAreUnresolved) {
    const System layer = System::from_lattice(testing::small_spec(2, 4, false));
    Box box;
    box.dim = 3;
    box.lo = Vec3(-5, -5, -5);
    box.hi = Vec3(15, 15, 5);
    Matrix x = Matrix::Zero(3, layer.size());
    x.topRows(2) = layer.positions();
    const Fit f = fit(box, x);
    const Matrix L = velocity_gradients(f.stencil, Matrix::Random(3, layer.size()));
    EXPECT_TRUE(L.allFinite());
    EXPECT_EQ(f.stencil.confidence.maxCoeff(), 0.0);
}

TEST(VelocityGradient, NearlyCollinearFitIsFiniteAndBlendsSmoothly) {
    // Bend a collinear triple by a small angle: the isotropy crosses the blending band.
    Box box;
    box.dim = 2;
    box.lo = Vec3(-10, -10, 0);
    box.hi = Vec3(10, 10, 1);
    DissipationParams params;
    double previous = -1.0;
    bool saw_partial = false;
    for (double bend = 0.0; bend <= 0.2; bend += 0.005) {
        Matrix x(2, 3);
        x << -1, 0, 1,
             bend, 0, bend;
        const Fit f = fit(box, x, params);
        const double chi = f.stencil.confidence[1];
        EXPECT_GE(chi, previous);
        previous = chi;
        saw_partial = saw_partial || (chi > 0.0 && chi < 1.0);
        EXPECT_TRUE(velocity_gradients(f.stencil, Matrix::Random(2, 3)).allFinite());
    }
    EXPECT_TRUE(saw_partial);
    EXPECT_EQ(previous, 1.0);
}

TEST(VelocityGradient, WeightKernelIsTwiceContinuousAtItsSupport) {
    const double R = 2.0, h = 1e-4;
    EXPECT_EQ(compact_bump(0.0, R), 1.0);
    EXPECT_EQ(compact_bump(R, R), 0.0);
    EXPECT_NEAR(compact_bump(R - h, R), 0.0, 1e-10);
    EXPECT_NEAR(compact_bump_derivative(R - h, R), 0.0, 1e-6);
    const double second = (compact_bump_derivative(R - h, R) - compact_bump_derivative(R - 2 * h, R)) / h;
    EXPECT_NEAR(second, 0.0, 1e-2);
    for (double r = 0.1; r < R; r += 0.17) {
        const double fd = (compact_bump(r + 1e-6, R) - compact_bump(r - 1e-6, R)) / 2e-6;
        EXPECT_NEAR(compact_bump_derivative(r, R), fd, 1e-8);
    }
}

TEST(VelocityGradient, RejectsNeighbourListShorterThanTheSupport) {
    const System sys = System::from_lattice(testing::small_spec(2, 6, true));
    NeighborList list(1.5, 0.2);
    list.build(sys.box(), sys.positions());
    EXPECT_THROW(build_gradient_stencil(sys.box(), sys.positions(), list, DissipationParams{}, 1.0), Error);
}

TEST(DissipationParams, ValidateNamesTheKey) {
    DissipationParams p;
    p.eta = -1.0;
    try {
        p.validate();
        FAIL() << "negative eta accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("eta"), std::string::npos);
    }
    p = DissipationParams{};
    p.isotropy_full = p.isotropy_floor / 2;
    EXPECT_THROW(p.validate(), Error);
    EXPECT_EQ(parse_dissipation_weight("unit"), DissipationWeight::Unit);
    EXPECT_THROW(parse_dissipation_weight("bogus"), Error);
}

}  // namespace
}  // namespace mesotherm
