// The assembled model: its RHS split, its exact Jacobian against finite differences, and its
// instantaneous energy balance.

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstring>

#include "mesotherm/error.hpp"
#include "mesotherm/jacobian_check.hpp"
#include "mesotherm/model.hpp"
#include "support/configurations.hpp"

namespace mesotherm {
namespace {

struct ModelCase {
    int dim;
    bool periodic;
    MixingMode mixing;
    PairForm pair;
    HeatClosure closure;
    HeatingMode heating;
    bool groups;
};

std::string case_name(const ModelCase& c) {
    std::string s = std::to_string(c.dim) + "D";
    s += c.periodic ? "Periodic" : "Free";
    s += c.mixing == MixingMode::Constant ? "Const" : c.mixing == MixingMode::Linear ? "Linear" : "FirstOrder";
    s += c.pair == PairForm::Ostermeyer ? "Ostermeyer" : "LJ";
    s += c.closure == HeatClosure::Consistent ? "Consistent" : "PaperClosure";
    s += c.heating == HeatingMode::Local ? "Local" : "PaperHeating";
    if (c.groups) s += "Groups";
    return s;
}

ModelOptions options_for(const ModelCase& c) {
    ModelOptions o;
    o.potential.pair = c.pair;
    o.potential.mixing = c.mixing;
    o.potential.alpha = 0.6;
    o.potential.Tc = 1.0;
    o.potential.Tm = 0.5;
    o.potential.width = 0.2;
    o.potential.pair_cutoff = 1.8;
    o.potential.kernel_radius = 1.8;
    o.dissipation_enabled = true;
    o.dissipation.eta = 0.7;
    o.dissipation.zeta = 0.4;
    o.dissipation.radius = 1.7;
    // The consistent closure needs c + dE/dT > 0: dE/dT is large inside the first-order step.
    o.heat.capacity = c.closure == HeatClosure::Consistent ? 25.0 : 2.0;
    o.heat.conductivity = 0.3;
    o.heat.radius = 1.6;
    o.heat.closure = c.closure;
    o.heat.heating = c.heating;
    if (c.groups) {
        GroupCondition wall;
        wall.group = "bottom";
        wall.hold_velocity = true;
        wall.velocity = Vec3(0.2, 0.0, 0.0);
        wall.hold_temperature = true;
        wall.temperature = 0.3;
        GroupCondition push;
        push.group = "top";
        push.force = Vec3(0.1, -0.05, 0.02);
        o.conditions = {wall, push};
    }
    return o;
}

System system_for(const ModelCase& c) {
    System s = testing::disordered_crystal(testing::small_spec(c.dim, c.dim == 2 ? 5 : 3, c.periodic), 0.08, 11,
                                           0.1, 0.8, 0.3);
    Region bottom;
    bottom.hi[1] = s.box().lo[1] + 1.0;
    Region top;
    top.lo[1] = s.box().hi[1] - 1.2;
    s.add_group("bottom", bottom);
    s.add_group("top", top);
    return s;
}

class ModelJacobian : public ::testing::TestWithParam<ModelCase> {};

TEST_P(ModelJacobian, EveryBlockMatchesFiniteDifferences) {
    const ModelCase c = GetParam();
    Model model(system_for(c), options_for(c));
    const Vector y = model.initial_state();
    for (RhsPart part : {RhsPart::Full, RhsPart::Explicit, RhsPart::Implicit}) {
        JacobianCheckOptions o;
        o.part = part;
        const JacobianCheckResult r = check_jacobian(model, 0.0, y.data(), o);
        for (const auto& [block, error] : r.block_error) {
            EXPECT_LT(error, 1e-6) << "part " << int(part) << " block " << block;
        }
    }
}

TEST_P(ModelJacobian, MatrixFreeProductIsTheJacobianTimesTheVector) {
    // Every term's own directional derivative, with no assembled matrix, against the assembled
    // Jacobian times v and against central differences of the RHS along v.
    const ModelCase c = GetParam();
    Model model(system_for(c), options_for(c));
    const Vector y = model.initial_state();
    Vector v(y.size());
    for (Eigen::Index k = 0; k < v.size(); ++k) v[k] = std::sin(0.7 * double(k) + 0.3);
    for (RhsPart part : {RhsPart::Full, RhsPart::Explicit, RhsPart::Implicit}) {
        Vector product(y.size()), assembled(y.size());
        model.jacobian_times_vector(0.0, y.data(), v.data(), product.data(), part);
        CsrMatrix jac;
        model.jacobian(0.0, y.data(), part, jac);
        jac.multiply(v.data(), assembled.data());
        const double scale = assembled.cwiseAbs().maxCoeff() + 1e-300;
        EXPECT_LT((product - assembled).cwiseAbs().maxCoeff(), 1e-11 * scale) << "part " << int(part);
        const double h = 1e-6;
        const Vector yp = y + h * v, ym = y - h * v;
        Vector fp(y.size()), fm(y.size());
        model.rhs(0.0, yp.data(), fp.data(), part);
        model.rhs(0.0, ym.data(), fm.data(), part);
        const Vector difference = (fp - fm) / (2.0 * h);
        EXPECT_LT((product - difference).cwiseAbs().maxCoeff(), 1e-6 * scale) << "part " << int(part);
    }
}

TEST_P(ModelJacobian, ValuesWrittenIntoThePatternAreTheJacobian) {
    // The sparse solvers' path: values straight into a buffer laid out as jacobian_pattern(),
    // which holds every diagonal entry, equal to the copied jacobian().
    const ModelCase c = GetParam();
    Model model(system_for(c), options_for(c));
    const Vector y = model.initial_state();
    const CsrMatrix* pattern = model.jacobian_pattern();
    ASSERT_NE(pattern, nullptr);
    for (std::int64_t r = 0; r < pattern->rows; ++r) {
        const auto first = pattern->col_index.begin() + pattern->row_start[r];
        const auto last = pattern->col_index.begin() + pattern->row_start[r + 1];
        ASSERT_TRUE(std::binary_search(first, last, r)) << "no diagonal in row " << r;
    }
    for (RhsPart part : {RhsPart::Full, RhsPart::Explicit, RhsPart::Implicit}) {
        CsrMatrix jac;
        model.jacobian(0.0, y.data(), part, jac);
        std::vector<double> values(static_cast<std::size_t>(pattern->nonzeros()), std::nan(""));
        model.jacobian_values(0.0, y.data(), part, values.data());
        EXPECT_EQ(jac.row_start, pattern->row_start);
        EXPECT_EQ(jac.col_index, pattern->col_index);
        EXPECT_EQ(jac.values, values) << "part " << int(part);
    }
}

TEST_P(ModelJacobian, ExplicitPlusImplicitIsTheFullRhs) {
    const ModelCase c = GetParam();
    Model model(system_for(c), options_for(c));
    const Vector y = model.initial_state();
    Vector full(y.size()), fe(y.size()), fi(y.size());
    model.rhs(0.0, y.data(), full.data(), RhsPart::Full);
    model.rhs(0.0, y.data(), fe.data(), RhsPart::Explicit);
    model.rhs(0.0, y.data(), fi.data(), RhsPart::Implicit);
    EXPECT_LT((fe + fi - full).cwiseAbs().maxCoeff(), 1e-12 * full.cwiseAbs().maxCoeff());
}

TEST_P(ModelJacobian, EnergyChangesOnlyByTheBoundaryFlows) {
    // dH/dt along f equals the reported flow rates: holders, reservoirs, external forces and
    // (paper closure only) the closure defect.
    const ModelCase c = GetParam();
    Model model(system_for(c), options_for(c));
    const Vector y = model.initial_state();
    Vector f(y.size());
    model.rhs(0.0, y.data(), f.data(), RhsPart::Full);
    const double h = 1e-5;
    const Vector yp = y + h * f, ym = y - h * f;
    const double dH = (model.energy(0.0, yp.data()) - model.energy(0.0, ym.data())) / (2 * h);
    // Flow rates at y: accumulate over a tiny interval and divide.
    model.reset_flows(0.0, y.data());
    model.step_accepted(1.0, y.data());
    const EnergyFlows& flows = model.flows();
    const double rate = flows.supplied() + flows.closure_defect;
    const double scale = std::abs(flows.dissipated) + std::abs(rate) + 1e-3;
    EXPECT_NEAR(dH, rate, 1e-6 * scale) << "dissipated " << flows.dissipated;
    if (c.closure == HeatClosure::Consistent || c.mixing == MixingMode::Constant && c.pair == PairForm::LennardJones) {
        EXPECT_NEAR(flows.closure_defect, 0.0, 1e-12 * scale);
    }
    EXPECT_GT(flows.dissipated, 0.0);
}

INSTANTIATE_TEST_SUITE_P(
    Configurations, ModelJacobian,
    ::testing::Values(
        ModelCase{2, true, MixingMode::Linear, PairForm::LennardJones, HeatClosure::Paper, HeatingMode::Local, false},
        ModelCase{2, false, MixingMode::FirstOrder, PairForm::Ostermeyer, HeatClosure::Consistent, HeatingMode::Paper, false},
        ModelCase{2, true, MixingMode::Linear, PairForm::Ostermeyer, HeatClosure::Consistent, HeatingMode::Local, true},
        ModelCase{2, false, MixingMode::Constant, PairForm::LennardJones, HeatClosure::Paper, HeatingMode::Paper, true},
        ModelCase{3, true, MixingMode::Linear, PairForm::Ostermeyer, HeatClosure::Consistent, HeatingMode::Local, false},
        ModelCase{3, false, MixingMode::FirstOrder, PairForm::LennardJones, HeatClosure::Paper, HeatingMode::Paper, true}),
    [](const auto& info) { return case_name(info.param); });

TEST(Model, HeldGroupsKeepTheirVelocityAndTemperature) {
    const ModelCase c{2, true, MixingMode::Linear, PairForm::LennardJones, HeatClosure::Paper, HeatingMode::Local, true};
    Model model(system_for(c), options_for(c));
    const Vector y = model.initial_state();
    Vector f(y.size());
    model.rhs(0.0, y.data(), f.data(), RhsPart::Full);
    const StateLayout L = model.layout();
    for (int i : model.system().group("bottom").members) {
        EXPECT_DOUBLE_EQ(L.velocities(y.data())(0, i), 0.2);
        EXPECT_DOUBLE_EQ(L.temperatures(y.data())[i], 0.3);
        EXPECT_EQ(L.velocities(f.data()).col(i).norm(), 0.0);
        EXPECT_EQ(L.temperatures(f.data())[i], 0.0);
        EXPECT_DOUBLE_EQ(L.positions(f.data())(0, i), 0.2);
    }
}

TEST(Model, RejectsAConditionOnAnUnknownGroup) {
    const ModelCase c{2, true, MixingMode::Linear, PairForm::LennardJones, HeatClosure::Paper, HeatingMode::Local, false};
    ModelOptions o = options_for(c);
    GroupCondition g;
    g.group = "nowhere";
    o.conditions.push_back(g);
    EXPECT_THROW(Model(system_for(c), o), Error);
}

TEST(Model, RejectsOverlappingParticles) {
    const ModelCase c{2, true, MixingMode::Linear, PairForm::LennardJones, HeatClosure::Paper, HeatingMode::Local, false};
    System s = system_for(c);
    s.positions().col(3) = s.positions().col(4);
    EXPECT_THROW(Model(s, options_for(c)), Error);
}

TEST(Model, NonFiniteStateIsAnError) {
    const ModelCase c{2, true, MixingMode::Linear, PairForm::LennardJones, HeatClosure::Paper, HeatingMode::Local, false};
    Model model(system_for(c), options_for(c));
    Vector y = model.initial_state();
    y[y.size() - 1] = std::nan("");
    Vector f(y.size());
    EXPECT_THROW(model.rhs(0.0, y.data(), f.data(), RhsPart::Full), Error);
}

// A trial state that moved a particle beyond half the skin gets a list rebuilt there (the step
// is not cut), and its RHS is the one a model built at that state gives, bit for bit (evaluation
// is pure); only a particle moved beyond an interaction range is refused, recoverably.
TEST(Model, TrialStateBeyondHalfTheSkinRebuildsTheListAndGivesTheSameRhs) {
    const ModelCase c{2, true, MixingMode::Linear, PairForm::LennardJones, HeatClosure::Paper, HeatingMode::Local, false};
    const ModelOptions o = options_for(c);
    Model model(system_for(c), o);
    Vector y = model.initial_state();
    Vector f(y.size());
    model.rhs(0.0, y.data(), f.data(), RhsPart::Full);
    const StateLayout L = model.layout();
    const std::int64_t builds = model.neighbor_rebuilds();
    L.positions(y.data())(0, 5) += 0.75 * o.skin * o.potential.r0;  // beyond skin / 2, well within the range
    model.rhs(0.0, y.data(), f.data(), RhsPart::Full);
    EXPECT_EQ(model.trial_rebuilds(), 1);
    EXPECT_EQ(model.refused_states(), 0);
    EXPECT_EQ(model.neighbor_rebuilds(), builds + 1);
    System moved = system_for(c);
    moved.positions() = L.positions(y.data());
    Model fresh(moved, o);
    Vector g(y.size());
    fresh.rhs(0.0, y.data(), g.data(), RhsPart::Full);
    EXPECT_EQ(std::memcmp(f.data(), g.data(), sizeof(double) * std::size_t(f.size())), 0)
        << "the RHS depends on which list served it";

    Vector far = y;
    const double range = std::max({o.potential.kernel_radius, o.potential.pair_cutoff, o.dissipation.radius,
                                   o.heat.radius}) * o.potential.r0;
    ASSERT_LT(1.2 * range, 0.5 * model.system().box().length(1)) << "the periodic image would be nearer";
    L.positions(far.data())(1, 7) += 1.2 * range;  // beyond every interaction range
    EXPECT_THROW(model.rhs(0.0, far.data(), f.data(), RhsPart::Full), StepTooLarge);
    EXPECT_EQ(model.refused_states(), 1);
    EXPECT_EQ(model.trial_rebuilds(), 1);
}

TEST(Model, ParticleFieldsAddUpToTheModelsTotals) {
    const ModelCase c{2, true, MixingMode::Linear, PairForm::Ostermeyer, HeatClosure::Paper, HeatingMode::Local, false};
    Model model(system_for(c), options_for(c));
    const Vector y = model.initial_state();
    const ParticleFields fields = model.particle_fields(y.data());
    const EnergyParts parts = model.energy_parts(y.data());
    const int n = model.layout().particles;
    ASSERT_EQ(fields.pair_weight.size(), n);
    EXPECT_NEAR(fields.potential_energy.sum(), parts.potential, 1e-12 * std::abs(parts.potential));
    // Conduction moves heat around; only dissipative heating (2 D in total) remains in the sum.
    EXPECT_NEAR(fields.heating_power.sum(), 2.0 * parts.dissipation_rate, 1e-10 * parts.dissipation_rate);
    const ConstVectorMap T = model.layout().temperatures(y.data());
    for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(fields.pair_weight[i], 1.0 - T[i] / options_for(c).potential.Tc, 1e-12);  // T < 0.98 Tc here
        EXPECT_GT(fields.density[i], 0.0);
    }
}

TEST(Model, StrainRateFieldOfASimpleShearIsItsRate) {
    // v_x = g y on a periodic-free strip: S = [[0, g/2], [g/2, 0]], |S| = g / sqrt(2) everywhere inside.
    const ModelCase c{2, false, MixingMode::Constant, PairForm::LennardJones, HeatClosure::Paper, HeatingMode::Local, false};
    System s = testing::disordered_crystal(testing::small_spec(2, 6, true), 0.0, 1);
    const double g = 0.3;
    for (int i = 0; i < s.size(); ++i) s.velocities().col(i) << g * s.positions()(1, i), 0.0;
    // Velocities are not periodic across y, so look only at particles well inside in y.
    Model model(s, options_for(c));
    const Vector y = model.initial_state();
    const ParticleFields fields = model.particle_fields(y.data());
    const double lo = s.box().lo[1] + 2.0, hi = s.box().hi[1] - 2.0;
    int inside = 0;
    for (int i = 0; i < s.size(); ++i) {
        const double py = s.positions()(1, i);
        if (py < lo || py > hi) continue;
        ++inside;
        EXPECT_NEAR(fields.strain_rate[i], g / std::sqrt(2.0), 1e-10) << "particle " << i;
    }
    EXPECT_GT(inside, 5);
}

/// Solves P z = r with the preconditioner of @p options set up at gamma and checks z against a known
/// z whose r was made with the exact vv and TT blocks of the Jacobian; returns max |z - solved| over
/// the velocity entries and over the temperature entries.
std::pair<double, double> preconditioner_block_errors(const System& system, const ModelOptions& options) {
    Model model(system, options);
    const Vector y = model.initial_state();
    const double gamma = 0.05;
    model.preconditioner_setup(0.0, y.data(), gamma, RhsPart::Full);
    const StateLayout L = model.layout();
    // Build r = P z for a known z, using the exact vv and TT blocks from the Jacobian.
    CsrMatrix jac;
    model.jacobian(0.0, y.data(), RhsPart::Full, jac);
    Vector z(y.size());
    for (Eigen::Index k = 0; k < z.size(); ++k) z[k] = std::cos(0.3 * double(k));
    Vector r = z;
    const auto nv = L.block_size(Block::Velocity);
    for (std::int64_t row = L.offset(Block::Velocity); row < L.size(); ++row) {
        const bool t_row = row >= L.offset(Block::Temperature);
        for (std::int64_t k = jac.row_start[row]; k < jac.row_start[row + 1]; ++k) {
            const std::int64_t col = jac.col_index[k];
            const bool same_block = t_row ? col >= L.offset(Block::Temperature)
                                          : (col >= L.offset(Block::Velocity) && col < L.offset(Block::Temperature));
            if (same_block) r[row] -= gamma * jac.values[k] * z[col];
        }
    }
    r.head(nv) -= gamma * z.segment(nv, nv);
    Vector solved(y.size());
    model.preconditioner_solve(r.data(), solved.data());
    const Vector error = (solved - z).cwiseAbs();
    return {error.head(2 * nv).maxCoeff(), error.tail(L.block_size(Block::Temperature)).maxCoeff()};
}

/// Local heating couples temperatures within one list hop, so the compact temperature block is exact;
/// paper heating (q_k = v_k . dD/dv_k) also reaches, through the weights of k's stencils, particles
/// two hops away, which the one-hop block leaves out (measured: 8e-6 of the solution here).
double compact_temperature_tolerance(const ModelCase& c) { return c.heating == HeatingMode::Local ? 1e-10 : 1e-4; }

TEST_P(ModelJacobian, PreconditionerSolvesItsOwnBlockSystem) {
    // The preconditioner assembles its vv and TT blocks on its own (the terms skip position
    // couplings for it): the exact blocks must be those of the full Jacobian, in every configuration.
    const ModelCase c = GetParam();
    ModelOptions options = options_for(c);
    options.velocity_block = VelocityBlock::Exact;
    const auto [velocity, temperature] = preconditioner_block_errors(system_for(c), options);
    EXPECT_LT(velocity, 1e-10);
    EXPECT_LT(temperature, 1e-10);
}

TEST_P(ModelJacobian, CompactPreconditionerCoveringTheStencilIsTheExactOne) {
    // A compact block whose radius takes in the whole dissipation stencil is the exact block on its
    // own pattern (stencil sharing instead of two list hops): its assembly, members and pattern are
    // checked against the Jacobian. The temperature block holds one list hop (see the next test).
    const ModelCase c = GetParam();
    ModelOptions options = options_for(c);
    options.velocity_block = VelocityBlock::Compact;
    options.compact_block_radius = options.dissipation.radius;
    const auto [velocity, temperature] = preconditioner_block_errors(system_for(c), options);
    EXPECT_LT(velocity, 1e-10);
    EXPECT_LT(temperature, compact_temperature_tolerance(c));
}

TEST_P(ModelJacobian, CompactPreconditionerKeepsTheTemperatureBlockExact) {
    // The default compact velocity block approximates; its temperature block holds one list hop.
    const ModelCase c = GetParam();
    ModelOptions options = options_for(c);
    options.velocity_block = VelocityBlock::Compact;
    const auto [velocity, temperature] = preconditioner_block_errors(system_for(c), options);
    EXPECT_LT(temperature, compact_temperature_tolerance(c));
    if (options.dissipation_enabled) EXPECT_GT(velocity, 1e-6) << "the compact block should differ from the exact one";
}

}  // namespace
}  // namespace mesotherm
