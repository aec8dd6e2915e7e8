#include <gtest/gtest.h>

#include <random>
#include <set>
#include <utility>

#include "mesotherm/error.hpp"
#include "mesotherm/neighbors.hpp"
#include "support/configurations.hpp"

namespace mesotherm {
namespace {

std::set<std::pair<int, int>> as_set(const std::vector<NeighborPair>& pairs) {
    std::set<std::pair<int, int>> s;
    for (const NeighborPair& p : pairs) s.insert({p.i, p.j});
    return s;
}

/// Particles scattered uniformly in a box (not a lattice), some outside on free axes.
Matrix scattered(const Box& box, int n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    Matrix x(box.dim, n);
    for (int i = 0; i < n; ++i)
        for (int a = 0; a < box.dim; ++a) {
            const double margin = box.periodic(a) ? 0.3 : -0.1;  // periodic: also positions outside
            std::uniform_real_distribution<double> u(box.lo[a] - margin * box.length(a),
                                                     box.hi[a] + margin * box.length(a));
            x(a, i) = u(rng);
        }
    return x;
}

struct Case {
    int dim;
    bool periodic;
};

class NeighborAgreement : public ::testing::TestWithParam<Case> {};

TEST_P(NeighborAgreement, SamePairsAsBruteForceOnScatteredParticles) {
    const Case c = GetParam();
    Box box;
    box.dim = c.dim;
    box.hi = Vec3(7.3, 6.1, c.dim == 3 ? 5.2 : 1.0);
    for (int a = 0; a < 3; ++a) box.boundary[a] = c.periodic ? Boundary::Periodic : Boundary::Free;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        const Matrix x = scattered(box, c.dim == 2 ? 300 : 400, seed);
        NeighborList list(1.9, 0.3);
        list.build(box, x);
        EXPECT_EQ(as_set(list.pairs()), as_set(brute_force_pairs(box, x, 2.2))) << "seed " << seed;
        EXPECT_EQ(list.pairs().size(), brute_force_pairs(box, x, 2.2).size());
    }
}

TEST_P(NeighborAgreement, SamePairsAsBruteForceOnDisorderedCrystal) {
    const Case c = GetParam();
    const System s = testing::disordered_crystal(testing::small_spec(c.dim, c.dim == 2 ? 8 : 4, c.periodic), 0.2, 7);
    NeighborList list(2.0, 0.25);
    list.build(s.box(), s.positions());
    EXPECT_EQ(as_set(list.pairs()), as_set(brute_force_pairs(s.box(), s.positions(), 2.25)));
}

INSTANTIATE_TEST_SUITE_P(AllBoundaries, NeighborAgreement,
                         ::testing::Values(Case{2, true}, Case{2, false}, Case{3, true}, Case{3, false}),
                         [](const auto& info) {
                             return std::to_string(info.param.dim) + "D" +
                                    (info.param.periodic ? "Periodic" : "Free");
                         });

TEST(NeighborList, FullListIsTheSymmetricHalfList) {
    const System s = testing::disordered_crystal(testing::small_spec(2, 6, true), 0.1, 3);
    NeighborList list(1.5, 0.2);
    list.build(s.box(), s.positions());
    std::size_t total = 0;
    for (int i = 0; i < s.size(); ++i) {
        for (std::int64_t k = list.full_offsets()[i]; k < list.full_offsets()[i + 1]; ++k) {
            const int j = list.full_indices()[k];
            const auto key = std::make_pair(std::min(i, j), std::max(i, j));
            EXPECT_TRUE(as_set(list.pairs()).count(key));
            ++total;
        }
    }
    EXPECT_EQ(total, 2 * list.pairs().size());
}

TEST(NeighborList, PerfectHexLatticeHasSixNearestNeighbours) {
    const System s = System::from_lattice(testing::small_spec(2, 6, true));
    NeighborList list(1.05, 0.05);
    list.build(s.box(), s.positions());
    for (int i = 0; i < s.size(); ++i) EXPECT_EQ(list.full_offsets()[i + 1] - list.full_offsets()[i], 6);
}

TEST(NeighborList, RebuildsOnlyAfterHalfSkinDisplacement) {
    System s = System::from_lattice(testing::small_spec(2, 6, true));
    NeighborList list(1.5, 0.4);
    EXPECT_TRUE(list.update(s.box(), s.positions()));
    s.positions()(0, 5) += 0.19;
    EXPECT_FALSE(list.update(s.box(), s.positions()));
    s.positions()(1, 5) += 0.2;  // now |d| > 0.2 = skin / 2
    EXPECT_TRUE(list.update(s.box(), s.positions()));
    EXPECT_EQ(list.build_count(), 2);
}

TEST(NeighborList, PeriodicWrapAcrossTheBoundaryIsFound) {
    Box box;
    box.dim = 2;
    box.hi = Vec3(10, 10, 1);
    box.boundary = {Boundary::Periodic, Boundary::Periodic, Boundary::Free};
    Matrix x(2, 2);
    x << 0.1, 9.9, 5.0, 5.0;  // 0.2 apart through the x boundary
    NeighborList list(1.0, 0.1);
    list.build(box, x);
    ASSERT_EQ(list.pairs().size(), 1u);
    box.boundary[0] = Boundary::Free;
    list.build(box, x);
    EXPECT_TRUE(list.pairs().empty());
}

TEST(NeighborList, RejectsPeriodicBoxSmallerThanTwiceTheRange) {
    Box box;
    box.dim = 2;
    box.hi = Vec3(3, 10, 1);
    box.boundary = {Boundary::Periodic, Boundary::Periodic, Boundary::Free};
    NeighborList list(1.4, 0.2);
    EXPECT_THROW(list.build(box, Matrix::Zero(2, 1)), Error);
}

TEST(NeighborList, RejectsNonFinitePositions) {
    Box box;
    Matrix x = Matrix::Zero(2, 2);
    x(0, 1) = std::nan("");
    NeighborList list(1.0, 0.1);
    EXPECT_THROW(list.build(box, x), Error);
}

}  // namespace
}  // namespace mesotherm
