// Materials (docs/materials.md): each particle melts, dissipates and stores heat as its own
// material says; a bond between two materials conducts at the series mean of their
// conductivities; the Jacobian stays exact and the energy budget closes; one material given
// the case's own values changes nothing.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/jacobian_check.hpp"
#include "mesotherm/model.hpp"
#include "support/configurations.hpp"
#include "support/jacobian_checks.hpp"
#include "support/energy_rates.hpp"

namespace mesotherm {
namespace {

// Temperatures across the melting window of both materials, so alpha(T) and its derivatives
// differ from particle to particle.
System two_material_crystal(int dim) {
    System s = testing::disordered_crystal(testing::small_spec(dim, dim == 2 ? 5 : 3, true), 0.08, 21, 0.3, 0.8, 0.3);
    std::vector<int> left;
    const double middle = 0.5 * (s.box().lo[0] + s.box().hi[0]);
    for (int i = 0; i < s.size(); ++i)
        if (s.positions()(0, i) < middle) left.push_back(i);
    s.add_group("hard", left);
    return s;
}

Material hard_material() {
    Material m;
    m.name = "hard";
    m.Tm = 0.65;
    m.width = 0.3;
    m.eta = 1.4;
    m.zeta = 0.1;
    m.capacity = 20.0;
    m.conductivity = 1.1;
    return m;
}

ModelOptions two_material_options(HeatClosure closure) {
    ModelOptions o = testing::viscous_conducting_options();
    o.potential.mixing = MixingMode::FirstOrder;
    o.potential.Tm = 0.5;
    o.potential.width = 0.4;
    o.heat.closure = closure;
    o.heat.capacity = 15.0;  // above -dE/dT in the melting windows: the consistent closure's c + dE/dT > 0
    o.materials = {{"hard", hard_material()}};
    return o;
}

struct MaterialCase {
    int dim;
    HeatClosure closure;
};

class TwoMaterials : public ::testing::TestWithParam<MaterialCase> {};

TEST_P(TwoMaterials, JacobianMatchesFiniteDifferences) {
    const System s = two_material_crystal(GetParam().dim);
    Model model(s, two_material_options(GetParam().closure));
    const Vector y = model.initial_state();
    testing::expect_exact_jacobian(model, 0.0, y);
}

TEST_P(TwoMaterials, EnergyBudgetCloses) {
    const System s = two_material_crystal(GetParam().dim);
    Model model(s, two_material_options(GetParam().closure));
    const testing::EnergyRates rates = testing::energy_rates(model, 0.0, model.initial_state());
    EXPECT_NEAR(rates.along_flow, rates.of_flows, 1e-6 * (std::abs(rates.along_flow) + 1.0));
}

TEST_P(TwoMaterials, EveryPropertyOfTheMaterialReachesTheRates) {
    // Each property alone changed back to the default changes the rates: none is ignored.
    const System s = two_material_crystal(GetParam().dim);
    Model model(s, two_material_options(GetParam().closure));
    const Vector y = model.initial_state();
    Vector with(y.size());
    model.rhs(0.0, y.data(), with.data(), RhsPart::Full);
    const Material fallback = two_material_options(GetParam().closure).default_material();
    int property = 0;
    for (double Material::*field : {&Material::Tm, &Material::width, &Material::eta, &Material::zeta,
                                    &Material::capacity, &Material::conductivity}) {
        ++property;
        ModelOptions o = two_material_options(GetParam().closure);
        o.materials[0].material.*field = fallback.*field;
        Model other(s, o);
        Vector without(y.size());
        other.rhs(0.0, y.data(), without.data(), RhsPart::Full);
        EXPECT_GT((with - without).cwiseAbs().maxCoeff(), 1e-6 * with.cwiseAbs().maxCoeff())
            << "property " << property << " (Tm, width, eta, zeta, capacity, conductivity)";
    }
}

INSTANTIATE_TEST_SUITE_P(Materials, TwoMaterials,
                         ::testing::Values(MaterialCase{2, HeatClosure::Paper}, MaterialCase{2, HeatClosure::Consistent},
                                           MaterialCase{3, HeatClosure::Consistent}),
                         [](const auto& info) {
                             return std::to_string(info.param.dim) + "D" +
                                    (info.param.closure == HeatClosure::Paper ? "Paper" : "Consistent");
                         });

TEST(Materials, OneMaterialWithTheCasesOwnValuesChangesNothing) {
    const System s = two_material_crystal(2);
    ModelOptions plain = two_material_options(HeatClosure::Consistent);
    plain.materials.clear();
    ModelOptions same = plain;
    same.materials = {{"hard", plain.default_material()}};
    Model a(s, plain), b(s, same);
    const Vector y = a.initial_state();
    Vector ra(y.size()), rb(y.size());
    a.rhs(0.0, y.data(), ra.data(), RhsPart::Full);
    b.rhs(0.0, y.data(), rb.data(), RhsPart::Full);
    EXPECT_LT((ra - rb).cwiseAbs().maxCoeff(), 1e-13 * ra.cwiseAbs().maxCoeff());
}

// Two particles at r0 at rest, of conductivities a and b and capacities ca and cb: the bond
// carries 2ab/(a+b) (T_j - T_i) (Psi(r0) = 1), each particle warms at its own capacity.
TEST(Materials, ABondBetweenTwoMaterialsConductsAtTheSeriesMean) {
    Box box;
    box.dim = 2;
    box.lo = Vec3(-5, -5, 0);
    box.hi = Vec3(5, 5, 0);
    Matrix x(2, 2);
    x << 0.0, 1.0, 0.0, 0.0;
    System s(box, x);
    s.temperatures() << 0.2, 0.6;
    s.add_group("right", std::vector<int>{1});
    ModelOptions o;
    o.heat.conductivity = 0.5;
    o.heat.capacity = 2.0;
    Material other = o.default_material();
    other.name = "other";
    other.conductivity = 3.0;
    other.capacity = 0.25;
    o.materials = {{"right", other}};
    Model model(s, o);
    const Vector y = model.initial_state();
    Vector rate(y.size());
    model.rhs(0.0, y.data(), rate.data(), RhsPart::Full);
    const StateLayout layout = model.layout();
    const double flux = 2.0 * 0.5 * 3.0 / 3.5 * (0.6 - 0.2);
    EXPECT_NEAR(rate[layout.index(Block::Temperature, 0, 0)], flux / 2.0, 1e-12);
    EXPECT_NEAR(rate[layout.index(Block::Temperature, 1, 0)], -flux / 0.25, 1e-12);
    // An insulating material stops the flux.
    o.materials[0].material.conductivity = 0.0;
    Model insulated(s, o);
    insulated.rhs(0.0, y.data(), rate.data(), RhsPart::Full);
    EXPECT_EQ(rate[layout.index(Block::Temperature, 0, 0)], 0.0);
    EXPECT_EQ(bond_conductivity(0.5, 3.0), 2.0 * 0.5 * 3.0 / 3.5);
}

TEST(Materials, EachParticleMeltsAtItsOwnMaterialsTemperature) {
    // At T = 0.6 the default (Tm 0.5, width 0.05) is liquid and the hard material (Tm 0.8) solid.
    System s = two_material_crystal(2);
    s.set_uniform_temperature(0.6);
    ModelOptions o = two_material_options(HeatClosure::Paper);
    o.potential.width = 0.05;
    o.materials[0].material.Tm = 0.8;
    o.materials[0].material.width = 0.05;
    Model model(s, o);
    const ParticleFields fields = model.particle_fields(model.initial_state().data());
    const std::vector<int>& hard = s.group("hard").members;
    for (int i = 0; i < s.size(); ++i) {
        const bool is_hard = std::binary_search(hard.begin(), hard.end(), i);
        EXPECT_EQ(fields.pair_weight[i], is_hard ? 1.0 : 0.0) << i;
    }
}

TEST(Materials, BadAssignmentsAreRefusedByName) {
    const System s = two_material_crystal(2);
    ModelOptions twice = two_material_options(HeatClosure::Paper);
    Material again = hard_material();
    again.name = "again";
    twice.materials.push_back({"hard", again});
    EXPECT_THROW(Model(s, twice), Error);
    ModelOptions constant = two_material_options(HeatClosure::Paper);
    constant.potential.mixing = MixingMode::Constant;
    try {
        Model model(s, constant);
        FAIL() << "a Tm of its own under constant mixing was accepted";
    } catch (const Error& error) {
        EXPECT_NE(std::string(error.what()).find("material 'hard'"), std::string::npos) << error.what();
    }
    ModelOptions negative = two_material_options(HeatClosure::Paper);
    negative.materials[0].material.eta = -1.0;
    EXPECT_THROW(Model(s, negative), Error);
}

const char* two_bodies = R"(
[system]
box = {lo = [0.0, 0.0], hi = [20.0, 10.0]}
boundary = ["free", "free"]
[potential]
mixing = "first-order"
Tm = 0.45
[heat]
conductivity = 0.3
[[material]]
name = "steel"
Tm = 0.9
conductivity = 2.0
mass = 7.5
[[body]]
name = "slab"
shape = {kind = "box", lo = [1.0, 1.0], hi = [9.0, 9.0]}
material = "steel"
[[body]]
name = "soft"
shape = {kind = "box", lo = [11.0, 1.0], hi = [19.0, 9.0]}
)";

TEST(MaterialCaseFile, ABodyNamesItsMaterial) {
    const Case c = parse_case(two_bodies, "materials.toml");
    ASSERT_EQ(c.model.materials.size(), 1u);
    EXPECT_EQ(c.model.materials[0].group, "steel");
    EXPECT_EQ(c.model.materials[0].material.Tm, 0.9);
    EXPECT_EQ(c.model.materials[0].material.capacity, c.model.heat.capacity);  // not given: the case's
    const System s = build_system(c);
    const std::vector<int>& steel = s.group("steel").members;
    EXPECT_GT(steel.size(), 10u);
    for (int i = 0; i < s.size(); ++i) {
        const bool in_steel = std::binary_search(steel.begin(), steel.end(), i);
        EXPECT_EQ(s.masses()[i], in_steel ? 7.5 : 1.0) << i;
        EXPECT_EQ(in_steel, s.positions()(0, i) < 10.0) << i;
    }
    // The resolved text reads back to the same case.
    const Case again = parse_case(c.run_text, "materials.toml");
    EXPECT_EQ(again.run_text, c.run_text);
    EXPECT_EQ(again.model.materials.size(), 1u);
}

// The errors of each new key: tests/data/cases/material_*.toml (BadCaseFile.*).

}  // namespace
}  // namespace mesotherm
