// The preconditioner's velocity block in its three forms (ModelOptions::velocity_block): the scalar
// block is the mean diagonal of the compact one, all three keep rigid translations, the compact
// and scalar blocks are spectrally close to the exact one, and their threaded assembly gives the
// same bits for any thread count.

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "mesotherm/lattice.hpp"
#include "mesotherm/model.hpp"
#include "support/configurations.hpp"
#include "core/threading.hpp"

namespace mesotherm {
namespace {

/// A warm, disordered, moving periodic crystal of about @p cells^D cells.
System crystal(int dim, int cells, double disorder) {
    return testing::disordered_crystal(testing::small_spec(dim, cells, true), disorder, 11, 0.2, 0.4, 0.05);
}

ModelOptions viscous(VelocityBlock block) {
    ModelOptions o;
    o.dissipation_enabled = true;
    o.dissipation.eta = 1.0;
    o.dissipation.zeta = 1.0;
    o.heat.conductivity = 0.5;
    o.block_solver = BlockSolver::SparseLu;
    o.velocity_block = block;
    return o;
}

/// The velocity block I - gamma J_vv of @p block at the initial state, dense, D N square (a scalar
/// block is expanded to the identity on the components, as the preconditioner applies it).
Eigen::MatrixXd velocity_block(const System& system, VelocityBlock block, double gamma) {
    Model model(system, viscous(block));
    const Vector y = model.initial_state();
    const Model::PreconditionerBlocks blocks = model.assemble_preconditioner_blocks(0.0, y.data(), gamma, RhsPart::Full);
    const int dim = system.dim(), n = system.size();
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(std::int64_t(n) * dim, std::int64_t(n) * dim);
    const CsrMatrix& v = blocks.velocity;
    for (std::int64_t row = 0; row < v.rows; ++row)
        for (std::int64_t k = v.row_start[row]; k < v.row_start[row + 1]; ++k) {
            if (blocks.velocity_width == dim) {
                dense(row, v.col_index[k]) += v.values[k];
                continue;
            }
            for (int c = 0; c < dim; ++c) dense(row * dim + c, v.col_index[k] * dim + c) += v.values[k];
        }
    return dense;
}

/// gamma for which gamma times the stiffest rate of J_vv is @p stiffness.
double gamma_for(const System& system, double stiffness) {
    const Eigen::MatrixXd unit = velocity_block(system, VelocityBlock::Exact, 1.0);
    const Eigen::MatrixXd minus_j = unit - Eigen::MatrixXd::Identity(unit.rows(), unit.cols());
    return stiffness / Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (minus_j + minus_j.transpose()))
                           .eigenvalues()
                           .cwiseAbs()
                           .maxCoeff();
}

struct Spectrum {
    double smallest, largest;
    double condition() const { return largest / smallest; }
};

/// The eigenvalues of P^-1 A, A the exact block and P the other (both symmetric positive definite
/// here: equal masses), from the pencil (A, P).
Spectrum pencil(const Eigen::MatrixXd& exact, const Eigen::MatrixXd& approximation) {
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(exact, approximation);
    EXPECT_EQ(solver.info(), Eigen::Success);
    return {solver.eigenvalues().minCoeff(), solver.eigenvalues().maxCoeff()};
}

TEST(VelocityBlock, ScalarBlockIsTheMeanDiagonalOfTheCompactOne) {
    for (int dim : {2, 3}) {
        const System system = crystal(dim, dim == 2 ? 8 : 4, 0.05);
        const Eigen::MatrixXd compact = velocity_block(system, VelocityBlock::Compact, 0.3);
        const Eigen::MatrixXd scalar = velocity_block(system, VelocityBlock::Scalar, 0.3);
        double largest_difference = 0.0;
        for (int i = 0; i < system.size(); ++i)
            for (int j = 0; j < system.size(); ++j) {
                const double mean = compact.block(i * dim, j * dim, dim, dim).trace() / dim;
                largest_difference = std::max(largest_difference, std::abs(scalar(i * dim, j * dim) - mean));
                ASSERT_EQ(scalar(i * dim, j * dim), scalar(i * dim + dim - 1, j * dim + dim - 1));
            }
        EXPECT_LT(largest_difference, 1e-12 * compact.cwiseAbs().maxCoeff()) << dim << "D";
    }
}

TEST(VelocityBlock, EveryFormLeavesAUniformTranslationAlone) {
    // Dissipation vanishes for a uniform velocity, so (I - gamma J_vv) maps it to itself.
    for (int dim : {2, 3})
        for (VelocityBlock block : {VelocityBlock::Exact, VelocityBlock::Compact, VelocityBlock::Scalar}) {
            const System system = crystal(dim, dim == 2 ? 8 : 4, 0.05);
            const Eigen::MatrixXd a = velocity_block(system, block, 5.0);
            Eigen::VectorXd translation = Eigen::VectorXd::Zero(a.rows());
            for (Eigen::Index k = 0; k < translation.size(); k += dim) translation[k] = 1.0;  // along x
            EXPECT_LT((a * translation - translation).cwiseAbs().maxCoeff(), 1e-10 * a.cwiseAbs().maxCoeff())
                << dim << "D " << to_string(block);
            EXPECT_GT((a - Eigen::MatrixXd::Identity(a.rows(), a.cols())).cwiseAbs().maxCoeff(), 1.0)
                << "the block holds no dissipation";
        }
}

TEST(VelocityBlock, CompactAndScalarBlocksAreSpectrallyCloseToTheExactOne) {
    // Stiff as in a run at about a thousand times the explicit step limit. Measured condition
    // numbers of P^-1 A (this test prints them): 2D compact 3.9, scalar 5.5; 3D compact 7.0,
    // scalar 10.0 (one AMG V-cycle then adds its own). The bounds allow 1.5 times those; a block
    // that lost its zone-boundary structure (a pairwise operator, or the exact block cut at one
    // neighbour-list hop) gives 100 to 5000, or is indefinite.
    struct Bound {
        int dim;
        VelocityBlock block;
        double condition;
    };
    for (const Bound& bound : {Bound{2, VelocityBlock::Compact, 6.0}, Bound{2, VelocityBlock::Scalar, 8.5},
                               Bound{3, VelocityBlock::Compact, 10.5}, Bound{3, VelocityBlock::Scalar, 15.0}}) {
        const System system = crystal(bound.dim, bound.dim == 2 ? 10 : 4, 0.03);
        const double gamma = gamma_for(system, 1e3);
        const Spectrum s = pencil(velocity_block(system, VelocityBlock::Exact, gamma),
                                  velocity_block(system, bound.block, gamma));
        std::printf("%dD %s: eigenvalues of P^-1 A in [%.3g, %.3g], condition %.3g\n", bound.dim,
                    to_string(bound.block).c_str(), s.smallest, s.largest, s.condition());
        EXPECT_GT(s.smallest, 0.0);
        EXPECT_LT(s.condition(), bound.condition) << bound.dim << "D " << to_string(bound.block);
    }
}

/// x_j - x_i (minimum image), D entries.
Eigen::VectorXd separation(const System& system, int i, int j) {
    return system.box().displacement(system.positions().col(i).data(), system.positions().col(j).data()).head(system.dim());
}

/// The exact block with every coupling between particles farther apart than @p radius dropped.
Eigen::MatrixXd cut_beyond(const Eigen::MatrixXd& exact, const System& system, double radius) {
    const int dim = system.dim();
    Eigen::MatrixXd cut = exact;
    for (int i = 0; i < system.size(); ++i)
        for (int j = 0; j < system.size(); ++j)
            if (separation(system, i, j).norm() > radius)
                cut.block(i * dim, j * dim, dim, dim).setZero();
    return cut;
}

/// I + gamma K for the pairwise viscous operator K v_i = sum_j Phi(r_ij) e_ij e_ij^T (v_i - v_j) (a
/// DPD-like dashpot on every pair within the dissipation radius), scaled so that it matches the
/// exact block on the longest shear wave of the box.
Eigen::MatrixXd pairwise_block(const Eigen::MatrixXd& exact, const System& system, double radius) {
    const int dim = system.dim(), n = system.size();
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(exact.rows(), exact.cols());
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const Eigen::VectorXd d = separation(system, i, j);
            const double r = d.norm();
            if (i == j || r >= radius) continue;
            const double q = 1.0 - (r / radius) * (r / radius);
            const Eigen::MatrixXd t = q * q * q * (d / r) * (d / r).transpose();
            k.block(i * dim, i * dim, dim, dim) += t;
            k.block(i * dim, j * dim, dim, dim) -= t;
        }
    Eigen::VectorXd wave = Eigen::VectorXd::Zero(exact.rows());
    const double length = system.box().length(0);
    for (int i = 0; i < n; ++i) wave[i * dim + 1] = std::sin(2.0 * M_PI * system.positions()(0, i) / length);
    const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(exact.rows(), exact.cols());
    const double scale = wave.dot((exact - identity) * wave) / wave.dot(k * wave);
    return identity + scale * k;
}

TEST(VelocityBlock, OneHopOperatorsOfAnotherFormAreFarFromTheExactOne) {
    // The zero-energy modes of the least-squares strain rate (docs/theory.md, "Preconditioner")
    // make any one-hop operator that lacks them a poor preconditioner: the exact block cut at one
    // neighbour-list hop is indefinite, a pairwise dashpot operator has condition numbers in the
    // thousands (measured: this test prints them), against 4 to 10 for the compact forms.
    const System system = crystal(2, 10, 0.03);
    const double gamma = gamma_for(system, 1e4);
    const Eigen::MatrixXd exact = velocity_block(system, VelocityBlock::Exact, gamma);
    const ModelOptions options = viscous(VelocityBlock::Exact);
    const double list_radius = (options.dissipation.radius + options.skin) * options.potential.r0;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> cut(cut_beyond(exact, system, list_radius));
    std::printf("exact block cut at one list hop: smallest eigenvalue %.3g\n", cut.eigenvalues().minCoeff());
    EXPECT_LT(cut.eigenvalues().minCoeff(), 0.0) << "the cut block should be indefinite";
    const Spectrum pair = pencil(exact, pairwise_block(exact, system, options.dissipation.radius * options.potential.r0));
    std::printf("pairwise operator: eigenvalues of P^-1 A in [%.3g, %.3g], condition %.3g\n", pair.smallest,
                pair.largest, pair.condition());
    EXPECT_GT(pair.condition(), 500.0);
    const Spectrum scalar = pencil(exact, velocity_block(system, VelocityBlock::Scalar, gamma));
    EXPECT_LT(scalar.condition(), 0.05 * pair.condition());
}

TEST(VelocityBlock, ThreadedAssemblyGivesTheSameBitsForAnyThreadCount) {
    const System system = crystal(2, 24, 0.05);  // 1152 particles: threaded
    ASSERT_GE(system.size(), min_particles_for_threads);
    const int before = omp_get_max_threads();
    for (VelocityBlock block : {VelocityBlock::Exact, VelocityBlock::Compact, VelocityBlock::Scalar}) {
        std::vector<std::vector<double>> values;
        for (int threads : {1, 2, 3}) {
            omp_set_num_threads(threads);
            Model model(system, viscous(block));
            const Vector y = model.initial_state();
            values.push_back(model.assemble_preconditioner_blocks(0.0, y.data(), 0.7, RhsPart::Full).velocity.values);
        }
        EXPECT_EQ(values[0], values[1]) << to_string(block) << ": 1 and 2 threads";
        EXPECT_EQ(values[0], values[2]) << to_string(block) << ": 1 and 3 threads";
    }
    omp_set_num_threads(before);
}

}  // namespace
}  // namespace mesotherm
