#include <gtest/gtest.h>

#include <cmath>

#include "mesotherm/error.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/system.hpp"

namespace mesotherm {
namespace {

struct LatticeCase {
    LatticeKind kind;
    int atoms_per_cell;
};

class LatticeGeometry : public ::testing::TestWithParam<LatticeCase> {};

TEST_P(LatticeGeometry, CountsSpacingAndCoordinationArePerfect) {
    const LatticeCase c = GetParam();
    LatticeSpec spec;
    spec.kind = c.kind;
    spec.cells = {5, 4, 4};
    spec.spacing = 1.3;
    const System s = System::from_lattice(spec);
    const int dim = lattice_dimension(c.kind);
    EXPECT_EQ(s.dim(), dim);
    EXPECT_EQ(s.size(), 5 * 4 * (dim == 3 ? 4 : 1) * c.atoms_per_cell);

    NeighborList list(1.3 * 1.05, 0.01);
    list.build(s.box(), s.positions());
    for (int i = 0; i < s.size(); ++i) {
        EXPECT_EQ(list.full_offsets()[i + 1] - list.full_offsets()[i], coordination_number(c.kind));
        for (std::int64_t k = list.full_offsets()[i]; k < list.full_offsets()[i + 1]; ++k) {
            const int j = list.full_indices()[k];
            const double r = s.box().displacement(s.positions().col(i).data(), s.positions().col(j).data()).norm();
            EXPECT_NEAR(r, 1.3, 1e-12);
        }
    }
    // Number density of the perfect crystal.
    const double density = s.size() / s.box().volume();
    const double expected = c.kind == LatticeKind::Hex      ? 2.0 / (std::sqrt(3.0) * 1.69)
                            : c.kind == LatticeKind::Square ? 1.0 / 1.69
                            : c.kind == LatticeKind::Fcc    ? std::sqrt(2.0) / std::pow(1.3, 3)
                                                            : 1.0 / std::pow(1.3, 3);
    EXPECT_NEAR(density, expected, 1e-12 * expected);
}

INSTANTIATE_TEST_SUITE_P(AllKinds, LatticeGeometry,
                         ::testing::Values(LatticeCase{LatticeKind::Hex, 2}, LatticeCase{LatticeKind::Square, 1},
                                           LatticeCase{LatticeKind::Fcc, 4},
                                           LatticeCase{LatticeKind::SimpleCubic, 1}),
                         [](const auto& info) { return to_string(info.param.kind); });

TEST(Lattice, FreeAxesKeepTheCrystalInsideTheBox) {
    LatticeSpec spec;
    spec.kind = LatticeKind::Hex;
    spec.cells = {4, 3, 1};
    spec.boundary = {Boundary::Free, Boundary::Periodic, Boundary::Free};
    const System s = System::from_lattice(spec);
    for (int i = 0; i < s.size(); ++i) {
        EXPECT_GT(s.positions()(0, i), s.box().lo[0]);
        EXPECT_LT(s.positions()(0, i), s.box().hi[0]);
    }
}

TEST(Lattice, ParsesNamesAndRejectsUnknown) {
    EXPECT_EQ(parse_lattice_kind("fcc"), LatticeKind::Fcc);
    EXPECT_EQ(parse_lattice_kind("sc"), LatticeKind::SimpleCubic);
    EXPECT_THROW(parse_lattice_kind("bcc"), Error);
}

TEST(System, GroupsSelectParticlesByRegion) {
    LatticeSpec spec;
    spec.kind = LatticeKind::Square;
    spec.cells = {4, 4, 1};
    System s = System::from_lattice(spec);
    Region bottom;
    bottom.hi = Vec3(1e9, 0.5, 1e9);
    EXPECT_EQ(s.add_group("bottom", bottom).members.size(), 4u);
    EXPECT_EQ(s.group("bottom").members, (std::vector<int>{0, 1, 2, 3}));
    EXPECT_THROW(s.group("top"), Error);
}

TEST(System, ValidateRejectsOverlapsAndBadValues) {
    LatticeSpec spec;
    spec.kind = LatticeKind::Square;
    spec.cells = {4, 4, 1};
    System s = System::from_lattice(spec);
    EXPECT_NO_THROW(s.validate(0.5));
    s.positions().col(1) = s.positions().col(0) + Vec3(0.1, 0, 0).head(2);
    EXPECT_THROW(s.validate(0.5), Error);
    System t = System::from_lattice(spec);
    t.masses()[3] = 0.0;
    EXPECT_THROW(t.validate(), Error);
    EXPECT_THROW(t.set_uniform_temperature(-1.0), Error);
}

}  // namespace
}  // namespace mesotherm
