// Recursive coordinate bisection (src/parallel/decomposition.hpp): which process owns which
// particle. Serial: the decomposition is a pure function every process computes alike.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "mesotherm/error.hpp"
#include "mesotherm/lattice.hpp"
#include "mesotherm/system.hpp"
#include "parallel/decomposition.hpp"

namespace mesotherm {
namespace {

Box slab_box(int dim) {
    Box box;
    box.dim = dim;
    box.lo = Vec3::Zero();
    box.hi = Vec3(40.0, 10.0, 5.0);
    box.boundary[0] = Boundary::Periodic;
    return box;
}

Matrix scattered(const Box& box, int n, unsigned seed) {
    std::mt19937 random(seed);
    Matrix x(box.dim, n);
    for (int a = 0; a < box.dim; ++a) {
        std::uniform_real_distribution<double> u(box.lo[a], box.hi[a]);
        for (int i = 0; i < n; ++i) x(a, i) = u(random);
    }
    return x;
}

std::vector<int> counts_of(const std::vector<int>& owner, int ranks) {
    std::vector<int> counts(ranks, 0);
    for (int r : owner) {
        EXPECT_GE(r, 0);
        EXPECT_LT(r, ranks);
        if (r >= 0 && r < ranks) ++counts[r];
    }
    return counts;
}

TEST(Decomposition, CountsDifferByAtMostOnePerLevelOfBisection) {
    for (int dim : {2, 3}) {
        const Box box = slab_box(dim);
        const Matrix x = scattered(box, 1001, 3);
        for (int ranks = 1; ranks <= 9; ++ranks) {
            const std::vector<int> counts = counts_of(bisect_by_count(box, x, ranks), ranks);
            int levels = 0;
            while ((1 << levels) < ranks) ++levels;
            const auto [fewest, most] = std::minmax_element(counts.begin(), counts.end());
            EXPECT_LE(*most - *fewest, std::max(1, levels)) << dim << "D, " << ranks << " ranks";
            EXPECT_GT(*fewest, 0);
        }
    }
}

TEST(Decomposition, FirstCutRunsAcrossTheLongestAxis) {
    const Box box = slab_box(2);  // 40 x 10: two halves, left and right
    const Matrix x = scattered(box, 400, 5);
    const std::vector<int> owner = bisect_by_count(box, x, 2);
    double left_max = -1e300, right_min = 1e300;
    for (int i = 0; i < x.cols(); ++i) {
        if (owner[i] == 0) left_max = std::max(left_max, x(0, i));
        else right_min = std::min(right_min, x(0, i));
    }
    EXPECT_LE(left_max, right_min);
}

TEST(Decomposition, DependsOnPositionsFoldedIntoThePeriodicBox) {
    const Box box = slab_box(2);
    const Matrix x = scattered(box, 300, 9);
    Matrix shifted = x;
    for (int i = 0; i < x.cols(); i += 3) shifted(0, i) += (i % 2 == 0 ? 1 : -2) * box.length(0);  // periodic images
    EXPECT_EQ(bisect_by_count(box, x, 5), bisect_by_count(box, shifted, 5));
    EXPECT_DOUBLE_EQ(folded_coordinate(box, 0, -0.5), 39.5);
    EXPECT_DOUBLE_EQ(folded_coordinate(box, 1, -0.5), -0.5);  // free axis: unchanged
}

TEST(Decomposition, TiesAreBrokenByParticleIndexSoTheResultIsUnique) {
    LatticeSpec spec;  // a perfect crystal: many equal coordinates
    spec.cells = {12, 6, 1};
    const System crystal = System::from_lattice(spec);
    const std::vector<int> owner = bisect_by_count(crystal.box(), crystal.positions(), 4);
    EXPECT_EQ(owner, bisect_by_count(crystal.box(), crystal.positions(), 4));
    const std::vector<int> counts = counts_of(owner, 4);
    EXPECT_EQ(*std::max_element(counts.begin(), counts.end()) - *std::min_element(counts.begin(), counts.end()), 0);
}

TEST(Decomposition, MoreProcessesThanParticlesIsAnErrorNamingBoth) {
    const Box box = slab_box(2);
    const Matrix x = scattered(box, 3, 1);
    try {
        bisect_by_count(box, x, 4);
        FAIL() << "accepted";
    } catch (const Error& error) {
        EXPECT_NE(std::string(error.what()).find("3 particles"), std::string::npos) << error.what();
        EXPECT_NE(std::string(error.what()).find("4 processes"), std::string::npos) << error.what();
    }
}

}  // namespace
}  // namespace mesotherm
