// The term interface: a host's own term (a harmonic tether, written in tests/) joins the model
// with one line and is handled like the built-in ones: split, exact Jacobian, Jacobian-vector
// product, energy, integration.

#include <gtest/gtest.h>

#include <cmath>

#include "mesotherm/jacobian_check.hpp"
#include "mesotherm/model.hpp"
#include "mesotherm/simulation.hpp"
#include "support/configurations.hpp"
#include "support/harmonic_tether.hpp"

namespace mesotherm {
namespace {

System tethered_crystal() {
    return testing::disordered_crystal(testing::small_spec(2, 5, true), 0.05, 7, 0.2, 0.4, 0.2);
}

ModelOptions viscous_conducting() { return testing::viscous_conducting_options(); }

std::unique_ptr<Term> tether(const System& s, SplitPart part) {
    // Anchors a little off the particles, so the tether pulls from the start.
    Matrix anchors = s.positions();
    anchors.row(0).array() += 0.03;
    return std::make_unique<testing::HarmonicTether>(anchors, 2.5, part);
}

TEST(Terms, AHostTermEntersTheRhsOfItsOwnPart) {
    const System s = tethered_crystal();
    Model plain(s, viscous_conducting());
    Model tethered(s, viscous_conducting());
    tethered.add_term(tether(s, SplitPart::Explicit));
    const Vector y = plain.initial_state();
    const StateLayout L = plain.layout();
    for (RhsPart part : {RhsPart::Full, RhsPart::Explicit, RhsPart::Implicit}) {
        Vector f0(y.size()), f1(y.size());
        plain.rhs(0.0, y.data(), f0.data(), part);
        tethered.rhs(0.0, y.data(), f1.data(), part);
        const Matrix extra = L.velocities(f1.data()) - L.velocities(f0.data());
        if (part == RhsPart::Implicit) {
            EXPECT_EQ(extra.cwiseAbs().maxCoeff(), 0.0) << "an explicit term leaked into the implicit part";
        } else {
            // a_x of the tether: -k (x - anchor) / m = 2.5 * 0.03 (unit masses).
            EXPECT_NEAR(extra.row(0).minCoeff(), 2.5 * 0.03, 1e-12);
            EXPECT_NEAR(extra.row(0).maxCoeff(), 2.5 * 0.03, 1e-12);
            EXPECT_NEAR(extra.row(1).cwiseAbs().maxCoeff(), 0.0, 1e-12);
        }
    }
    EXPECT_NEAR(tethered.energy_parts(y.data()).potential - plain.energy_parts(y.data()).potential,
                0.5 * 2.5 * 0.03 * 0.03 * s.size(), 1e-12);
}

// Couples the first and the last particle of a crystal: far more than two neighbour hops apart.
class FarCoupling final : public Term {
public:
    const char* name() const override { return "far coupling"; }
    TermParts parts() const override {
        TermParts p;
        p.force = SplitPart::Explicit;
        return p;
    }
    void evaluate(const TermState&, TermOutputs&) override {}
    void add_jacobian(const TermState& state, JacobianSink& sink) override {
        const double block[4] = {1.0, 0.0, 0.0, 1.0};
        sink.add(Output::Force, Block::Position, 0, int(state.x.cols()) - 1, block);
    }
    void apply_jacobian(const TermState&, const TermDirection&, TermOutputs&) override {}
};

TEST(Terms, AJacobianBlockOutsideThePatternIsANamedError) {
    const System s = testing::disordered_crystal(testing::small_spec(2, 10, false), 0.05, 7, 0.2, 0.4, 0.2);
    ModelOptions o = viscous_conducting();
    Model model(s, o);
    auto far = std::make_unique<FarCoupling>();
    model.add_term(std::move(far));
    const Vector y = model.initial_state();
    CsrMatrix jac;
    try {
        model.jacobian(0.0, y.data(), RhsPart::Full, jac);
        ADD_FAILURE() << "no error for a block outside the pattern";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("outside the two-hop pattern"), std::string::npos) << what;
        EXPECT_NE(what.find("particle " + std::to_string(s.size() - 1)), std::string::npos) << what;
    }
}

TEST(Terms, AHostTermPassesTheJacobianCheck) {
    for (SplitPart part : {SplitPart::Explicit, SplitPart::Implicit}) {
        const System s = tethered_crystal();
        Model model(s, viscous_conducting());
        model.add_term(tether(s, part));
        const Vector y = model.initial_state();
        for (RhsPart p : {RhsPart::Full, RhsPart::Explicit, RhsPart::Implicit}) {
            JacobianCheckOptions o;
            o.part = p;
            const JacobianCheckResult r = check_jacobian(model, 0.0, y.data(), o);
            EXPECT_LT(r.max_error, 1e-6) << "worst block " << r.worst_block;
        }
    }
}

TEST(Terms, AHostTermConservesEnergyWhenIntegrated) {
    // Conservative model plus tether: H (with the tether's energy) stays constant under cvode-bdf.
    const System s = tethered_crystal();
    ModelOptions o;
    o.potential.pair_cutoff = 1.8;
    o.potential.kernel_radius = 1.8;
    o.potential.mixing = MixingMode::Constant;
    o.potential.alpha = 0.5;
    IntegratorOptions integrator;
    integrator.method = Method::CvodeBdf;
    integrator.rtol = 1e-9;
    integrator.atol_position = integrator.atol_velocity = integrator.atol_temperature = 1e-11;
    Simulation sim(s, o, integrator);
    sim.model().add_term(tether(s, SplitPart::Explicit));
    const Vector y0 = sim.model().initial_state();
    sim.restart(0.0, y0.data());
    const double h0 = sim.energy().total();
    sim.advance_to(2.0);
    const double tether_energy = 0.5 * 2.5 * 0.03 * 0.03 * s.size();
    EXPECT_GT(tether_energy, 1e-3);
    // Leaving the tether's energy out of H would miss by about tether_energy.
    EXPECT_LT(std::abs(sim.energy().total() - h0), 1e-3 * tether_energy);
    // The tether did work: the crystal moved towards the anchors.
    EXPECT_GT((sim.positions() - s.positions()).row(0).mean(), 1e-3);
}

}  // namespace
}  // namespace mesotherm
