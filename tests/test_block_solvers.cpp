// The block preconditioner's two ways of solving its stiff blocks: exact sparse LU and
// BoomerAMG (hypre). AMG must approximate the exact solve closely, leave the trajectory where
// LU's is (the preconditioner changes costs, not results) and be chosen by size on "auto".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>

#include "linear/block_solver.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/model.hpp"
#include "mesotherm/simulation.hpp"
#include "support/configurations.hpp"
#include "linear/open_mpi_leak_hooks.hpp"

namespace mesotherm {
namespace {

using testing::disordered_crystal;
using testing::small_spec;
using testing::viscous_conducting_options;

/// Very viscous (eta = zeta = 1e3), conducting: I - gamma J_vv is dominated by the viscous
/// operator, the case AMG is for.
ModelOptions stiff_options(BlockSolver solver) {
    ModelOptions o = viscous_conducting_options();
    o.dissipation.eta = o.dissipation.zeta = 1e3;
    o.heat.conductivity = 50.0;
    o.block_solver = solver;
    return o;
}

System stiff_crystal(int dim, bool periodic) {
    return disordered_crystal(small_spec(dim, dim == 2 ? 8 : 4, periodic), 0.04, 17, 0.1, 0.3, 0.05);
}

Vector preconditioned(const System& system, BlockSolver solver, const Vector& r) {
    Model model(system, stiff_options(solver));
    const Vector y = model.initial_state();
    model.preconditioner_setup(0.0, y.data(), 0.05, RhsPart::Full);
    Vector z(r.size());
    model.preconditioner_solve(r.data(), z.data());
    return z;
}

class AmgBlocks : public ::testing::TestWithParam<int> {};

TEST_P(AmgBlocks, ApproximateTheExactBlockSolveToAFewPercent) {
    const System system = stiff_crystal(GetParam(), true);
    const Eigen::Index n = Model(system, stiff_options(BlockSolver::SparseLu)).layout().size();
    Vector r(n);
    for (Eigen::Index k = 0; k < n; ++k) r[k] = std::cos(0.37 * double(k)) + 0.2 * std::sin(1.3 * double(k));
    const Vector exact = preconditioned(system, BlockSolver::SparseLu, r);
    const Vector amg = preconditioned(system, BlockSolver::Amg, r);
    const double relative = (amg - exact).norm() / exact.norm();
    std::printf("%dD, %lld unknowns: |z_amg - z_lu| / |z_lu| = %.2e\n", GetParam(), static_cast<long long>(n),
                relative);
    EXPECT_LT(relative, 5e-2);  // three V-cycles: 0.7 % in 2D, 2.8 % in 3D; a wrong block gives O(1)
    EXPECT_GT(relative, 0.0);  // it is AMG that ran, not a second LU
}

INSTANTIATE_TEST_SUITE_P(Dimensions, AmgBlocks, ::testing::Values(2, 3),
                         [](const auto& info) { return std::to_string(info.param) + "d"; });

/// A 1D Laplacian-plus-shift block of @p n rows (tridiagonal; @p wide adds the second
/// neighbours, another pattern), its values scaled by @p scale.
CsrMatrix shifted_laplacian(int n, double scale, bool wide) {
    CsrMatrix a;
    a.rows = a.cols = n;
    a.row_start.assign(1, 0);
    for (int i = 0; i < n; ++i) {
        for (int j = std::max(0, i - 2); j <= std::min(n - 1, i + 2); ++j) {
            const int distance = std::abs(i - j);
            if (distance == 2 && !wide) continue;
            a.col_index.push_back(j);
            a.values.push_back(distance == 0 ? scale * (wide ? 4.5 : 2.5) : distance == 1 ? -scale : -0.25 * scale);
        }
        a.row_start.push_back(a.nonzeros());
    }
    return a;
}

Vector amg_solution(BlockSolverBackend& solver, const CsrMatrix& a) {
    Vector r(a.rows), z(a.rows);
    for (Eigen::Index k = 0; k < r.size(); ++k) r[k] = std::sin(0.7 * double(k)) + 1.0;
    solver.factor(a, 1);
    solver.solve(r.data(), z.data());
    return z;
}

TEST(BlockSolvers, AmgRefactoredWithNewValuesOrANewPatternSolvesAsAFreshOne) {
    const CsrMatrix first = shifted_laplacian(300, 1.0, false), scaled = shifted_laplacian(300, 7.0, false),
                    wide = shifted_laplacian(300, 2.0, true);
    auto reused = make_amg_block_solver(3);
    const Vector z_first = amg_solution(*reused, first);
    // The same pattern: values written in place into hypre's matrix.
    const Vector z_scaled = amg_solution(*reused, scaled);
    EXPECT_EQ(z_scaled, amg_solution(*make_amg_block_solver(3), scaled));
    EXPECT_NEAR((z_scaled * 7.0 - z_first).norm() / z_first.norm(), 0.0, 1e-12);  // A/7 solved: 7 z
    // Another pattern: converted again.
    EXPECT_EQ(amg_solution(*reused, wide), amg_solution(*make_amg_block_solver(3), wide));
    EXPECT_EQ(amg_solution(*reused, first), z_first);
}

TEST(BlockPreconditioner, RescaledToANewGammaSolvesAsAFreshSetupThere) {
    const System system = stiff_crystal(2, true);
    Model fresh(system, stiff_options(BlockSolver::SparseLu)), rescaled(system, stiff_options(BlockSolver::SparseLu));
    const Vector y = fresh.initial_state();
    EXPECT_FALSE(rescaled.preconditioner_rescale(0.05, RhsPart::Full)) << "nothing set up to rescale";
    rescaled.preconditioner_setup(0.0, y.data(), 0.02, RhsPart::Full);
    EXPECT_FALSE(rescaled.preconditioner_rescale(0.05, RhsPart::Implicit)) << "blocks of another part";
    ASSERT_TRUE(rescaled.preconditioner_rescale(0.05, RhsPart::Full));
    fresh.preconditioner_setup(0.0, y.data(), 0.05, RhsPart::Full);
    Vector r(y.size()), z_fresh(y.size()), z_rescaled(y.size());
    for (Eigen::Index k = 0; k < r.size(); ++k) r[k] = std::cos(0.37 * double(k));
    fresh.preconditioner_solve(r.data(), z_fresh.data());
    rescaled.preconditioner_solve(r.data(), z_rescaled.data());
    EXPECT_LT((z_rescaled - z_fresh).norm(), 1e-12 * z_fresh.norm());
    // gamma 0.02 would give another z: the rescale did change the blocks.
    rescaled.preconditioner_setup(0.0, y.data(), 0.02, RhsPart::Full);
    Vector z_old(y.size());
    rescaled.preconditioner_solve(r.data(), z_old.data());
    EXPECT_GT((z_old - z_fresh).norm(), 1e-3 * z_fresh.norm());
}

IntegratorOptions gmres_bdf() {
    IntegratorOptions integrator;
    integrator.method = Method::CvodeBdf;
    integrator.linear_solver = LinearSolver::Gmres;
    integrator.rtol = 1e-8;
    integrator.atol_position = integrator.atol_velocity = integrator.atol_temperature = 1e-10;
    return integrator;
}

Vector state_after(const System& system, BlockSolver solver, double t) {
    Simulation sim(system, stiff_options(solver), gmres_bdf());
    sim.advance_to(t);
    EXPECT_GT(sim.stats().preconditioner_setups, 0);
    return Vector(Eigen::Map<const Vector>(sim.state(), sim.model().layout().size()));
}

TEST(BlockSolvers, TwoAmgSimulationsOnTwoThreadsGetTheirSolitaryResults) {
    const System system = stiff_crystal(2, true);
    const Vector alone = state_after(system, BlockSolver::Amg, 0.2);
    Vector first, second;
    std::thread a([&] { first = state_after(system, BlockSolver::Amg, 0.2); });
    std::thread b([&] { second = state_after(system, BlockSolver::Amg, 0.2); });
    a.join();
    b.join();
    EXPECT_EQ(first, alone);
    EXPECT_EQ(second, alone);
}

TEST(BlockSolvers, AmgAndLuGiveTheSameTrajectory) {
    const System system = stiff_crystal(2, false);
    const Vector lu = state_after(system, BlockSolver::SparseLu, 0.5);
    const Vector amg = state_after(system, BlockSolver::Amg, 0.5);
    const double difference = (amg - lu).cwiseAbs().maxCoeff();
    std::printf("|amg - lu| at t = 0.5: %.2e (state scale %.2e)\n", difference, lu.cwiseAbs().maxCoeff());
    EXPECT_LT(difference, 1e-5 * lu.cwiseAbs().maxCoeff());
}

TEST(BlockSolvers, AutomaticChoosesLuForSmallSystemsAndAmgAboveTheCrossover) {
    for (int dim : {2, 3}) {
        const int largest = largest_sparse_lu_preconditioner(dim);
        EXPECT_EQ(resolve_block_solver(BlockSolver::Automatic, 100, dim), BlockSolver::SparseLu);
        EXPECT_EQ(resolve_block_solver(BlockSolver::Automatic, largest, dim), BlockSolver::SparseLu);
        EXPECT_EQ(resolve_block_solver(BlockSolver::Automatic, largest + 1, dim), BlockSolver::Amg);
        EXPECT_EQ(resolve_block_solver(BlockSolver::SparseLu, 1000000, dim), BlockSolver::SparseLu);
        EXPECT_EQ(resolve_block_solver(BlockSolver::Amg, 10, dim), BlockSolver::Amg);
    }
    EXPECT_LT(largest_sparse_lu_preconditioner(3), largest_sparse_lu_preconditioner(2));
}

TEST(BlockSolvers, NamesRoundTripAndAnUnknownNameListsTheKnownOnes) {
    for (BlockSolver s : {BlockSolver::Automatic, BlockSolver::SparseLu, BlockSolver::Amg})
        EXPECT_EQ(parse_block_solver(to_string(s)), s);
    try {
        parse_block_solver("ilu");
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("auto, lu, amg"), std::string::npos) << e.what();
    }
}

TEST(BlockSolvers, TheCaseFileKeyReachesTheModel) {
    const Case c = parse_case("[integrator]\nlinear_solver = \"gmres\"\npreconditioner = \"amg\"\n", "amg.toml");
    EXPECT_EQ(c.model.block_solver, BlockSolver::Amg);
    EXPECT_NE(c.run_text.find("preconditioner = \"amg\""), std::string::npos) << c.run_text;
    try {
        parse_case("[integrator]\npreconditioner = \"jacobi\"\n", "bad.toml");
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("integrator.preconditioner"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace mesotherm
