// Pair potentials (eqs. 1-2), the C2 switching polynomial, Ostermeyer's s(T) and the mixing
// weights alpha(T): analytic values and finite-difference checks of every derivative.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "mesotherm/error.hpp"
#include "mesotherm/physics/mixing.hpp"
#include "mesotherm/physics/pair_potential.hpp"

namespace mesotherm {
namespace {

/// Central-difference first and second derivative of f at x with step h.
std::pair<double, double> central(const std::function<double(double)>& f, double x, double h) {
    const double fp = f(x + h), f0 = f(x), fm = f(x - h);
    return {(fp - fm) / (2.0 * h), (fp - 2.0 * f0 + fm) / (h * h)};
}

PotentialParams ostermeyer() {
    PotentialParams p;
    p.pair_cutoff = 2.5;  // the radii below are laid out for a 2.5 r0 cutoff
    p.pair = PairForm::Ostermeyer;
    p.Tc = 2.0;
    return p;
}

TEST(PairPotential, LennardJonesHasItsMinusV0MinimumAtR0) {
    PotentialParams p;
    p.pair_cutoff = 2.5;  // the radii below are laid out for a 2.5 r0 cutoff
    p.V0 = 1.7;
    p.r0 = 1.3;
    const PairPotential pair(p);
    const PairTerms t = pair.terms(p.r0);
    EXPECT_NEAR(t.energy(1.0), -p.V0, 1e-14);
    EXPECT_NEAR(t.first(1.0), 0.0, 1e-12);
    EXPECT_NEAR(t.second(1.0), 72.0 * p.V0 / (p.r0 * p.r0), 1e-10);
    // Unswitched far from the cutoff: phi = V0 [(r0/r)^12 - 2 (r0/r)^6].
    const double r = 1.5 * p.r0;
    EXPECT_NEAR(t.energy(1.0), -p.V0, 1e-14);
    EXPECT_NEAR(pair.terms(r).energy(1.0), p.V0 * (std::pow(1.5, -12) - 2.0 * std::pow(1.5, -6)), 1e-14);
}

TEST(PairPotential, DerivativesMatchFiniteDifferencesIncludingTheSwitchZone) {
    PotentialParams p;
    p.pair_cutoff = 2.5;  // the radii below are laid out for a 2.5 r0 cutoff
    const PairPotential pair(p);
    for (double r : {0.9, 1.0, 1.4, 2.05, 2.2, 2.4, 2.49}) {
        for (double s : {1.0, 0.3}) {
            const auto phi = [&](double x) { return pair.terms(x).energy(s); };
            const auto dphi = [&](double x) { return pair.terms(x).first(s); };
            const double d1 = central(phi, r, 1e-5).first;
            const double d2 = central(phi, r, 1e-4).second;
            const double h = 1e-6;
            const double d2b = (dphi(r + h) - dphi(r - h)) / (2 * h);
            const PairTerms t = pair.terms(r);
            EXPECT_NEAR(t.first(s), d1, 1e-6 * (1.0 + std::abs(d1))) << "r=" << r;
            EXPECT_NEAR(t.second(s), d2b, 1e-6 * (1.0 + std::abs(d2b))) << "r=" << r;
            EXPECT_NEAR(t.second(s), d2, 1e-3 * (1.0 + std::abs(d2))) << "r=" << r;
        }
    }
}

TEST(PairPotential, EnergyIsTwiceContinuouslyDifferentiableAtTheCutoff) {
    PotentialParams p;
    p.pair_cutoff = 2.5;  // the radii below are laid out for a 2.5 r0 cutoff
    const PairPotential pair(p);
    EXPECT_DOUBLE_EQ(pair.switch_start(), 2.0);
    const double eps = 1e-9;
    for (double edge : {pair.switch_start(), pair.cutoff()}) {
        const PairTerms below = pair.terms(edge - eps), above = pair.terms(edge + eps);
        EXPECT_NEAR(below.energy(1.0), above.energy(1.0), 1e-8);
        EXPECT_NEAR(below.first(1.0), above.first(1.0), 1e-7);
        EXPECT_NEAR(below.second(1.0), above.second(1.0), 1e-6);
    }
    const PairTerms outside = pair.terms(pair.cutoff() * 1.01);
    EXPECT_EQ(outside.energy(1.0), 0.0);
    EXPECT_EQ(outside.second(1.0), 0.0);
}

TEST(PairPotential, CoincidentParticlesAreAnError) {
    const PairPotential pair(PotentialParams{});
    EXPECT_THROW(pair.terms(0.0), Error);
}

TEST(AttractionScale, IsExactBelowTheBlendAndZeroAboveTc) {
    const PotentialParams p = ostermeyer();
    for (double u : {0.0, 0.3, 0.6, 0.85, 0.9}) {
        const TemperatureFactor s = attraction_scale(p, u * p.Tc);
        EXPECT_NEAR(s.value, std::sqrt(1.0 - u * u), 1e-15) << u;
        EXPECT_NEAR(s.first, -u / (std::sqrt(1.0 - u * u) * p.Tc), 1e-12) << u;
    }
    for (double u : {1.0, 1.2, 5.0}) {
        const TemperatureFactor s = attraction_scale(p, u * p.Tc);
        EXPECT_EQ(s.value, 0.0);
        EXPECT_EQ(s.first, 0.0);
        EXPECT_EQ(s.second, 0.0);
    }
    PotentialParams lj;
    EXPECT_EQ(attraction_scale(lj, 123.0).value, 1.0);
}

TEST(AttractionScale, RegularisedPieceIsC2MonotoneAndFinite) {
    const PotentialParams p = ostermeyer();
    const double junction = (1.0 - kAttractionScaleBlend) * p.Tc;
    const double eps = 1e-9;
    const TemperatureFactor below = attraction_scale(p, junction - eps), above = attraction_scale(p, junction + eps);
    EXPECT_NEAR(below.value, above.value, 1e-8);
    EXPECT_NEAR(below.first, above.first, 1e-7);
    EXPECT_NEAR(below.second, above.second, 1e-4);  // s''' ~ 1e4 times 2e-9
    const TemperatureFactor at_tc = attraction_scale(p, p.Tc - eps);
    EXPECT_NEAR(at_tc.value, 0.0, 1e-12);
    EXPECT_NEAR(at_tc.first, 0.0, 1e-8);
    EXPECT_NEAR(at_tc.second, 0.0, 1e-4);
    double previous = attraction_scale(p, junction).value;
    for (int k = 1; k <= 200; ++k) {
        const double T = junction + (p.Tc - junction) * k / 200.0;
        const TemperatureFactor s = attraction_scale(p, T);
        EXPECT_LE(s.value, previous + 1e-15);
        EXPECT_LE(s.first, 0.0);
        EXPECT_TRUE(std::isfinite(s.second));
        previous = s.value;
    }
}

TEST(AttractionScale, DerivativesMatchFiniteDifferences) {
    const PotentialParams p = ostermeyer();
    for (double u : {-0.3, 0.2, 0.7, 0.955, 0.97, 0.99, 0.999}) {
        const double T = u * p.Tc;
        const auto f = [&](double x) { return attraction_scale(p, x).value; };
        const auto g = [&](double x) { return attraction_scale(p, x).first; };
        const double h = 1e-7;
        const TemperatureFactor s = attraction_scale(p, T);
        EXPECT_NEAR(s.first, (f(T + h) - f(T - h)) / (2 * h), 1e-6 * (1 + std::abs(s.first))) << u;
        EXPECT_NEAR(s.second, (g(T + h) - g(T - h)) / (2 * h), 1e-5 * (1 + std::abs(s.second))) << u;
    }
}

struct MixingCase {
    MixingMode mode;
    double T;
};

class MixingDerivatives : public ::testing::TestWithParam<MixingCase> {};

TEST_P(MixingDerivatives, MatchFiniteDifferences) {
    PotentialParams p;
    p.pair_cutoff = 2.5;  // the radii below are laid out for a 2.5 r0 cutoff
    p.mixing = GetParam().mode;
    p.alpha = 0.4;
    p.Tc = 1.5;
    p.Tm = 0.6;
    p.width = 0.1;
    const double T = GetParam().T;
    const auto f = [&](double x) { return pair_weight(p, x).value; };
    const auto g = [&](double x) { return pair_weight(p, x).first; };
    const double h = 1e-7;
    const TemperatureFactor a = pair_weight(p, T);
    EXPECT_NEAR(a.first, (f(T + h) - f(T - h)) / (2 * h), 1e-6 * (1 + std::abs(a.first)));
    EXPECT_NEAR(a.second, (g(T + h) - g(T - h)) / (2 * h), 1e-5 * (1 + std::abs(a.second)));
    EXPECT_GE(a.value, p.mixing == MixingMode::Linear && T < 0 ? 1.0 : 0.0);
    if (T >= 0) EXPECT_LE(a.value, 1.0);
}

INSTANTIATE_TEST_SUITE_P(
    AllModes, MixingDerivatives,
    ::testing::Values(MixingCase{MixingMode::Constant, 0.3}, MixingCase{MixingMode::Linear, -0.1},
                      MixingCase{MixingMode::Linear, 0.0}, MixingCase{MixingMode::Linear, 0.7},
                      MixingCase{MixingMode::Linear, 1.49}, MixingCase{MixingMode::Linear, 1.5},
                      MixingCase{MixingMode::Linear, 1.51}, MixingCase{MixingMode::FirstOrder, 0.56},
                      MixingCase{MixingMode::FirstOrder, 0.6}, MixingCase{MixingMode::FirstOrder, 0.63}));

TEST(Mixing, LinearIsOneMinusTOverTcAwayFromTheRoundedCorner) {
    PotentialParams p;
    p.pair_cutoff = 2.5;  // the radii below are laid out for a 2.5 r0 cutoff
    p.mixing = MixingMode::Linear;
    p.Tc = 2.0;
    for (double u : {0.0, 0.25, 0.5, 0.75, 0.98}) EXPECT_NEAR(pair_weight(p, u * p.Tc).value, 1.0 - u, 1e-15);
    for (double u : {1.02, 1.5, 10.0}) EXPECT_EQ(pair_weight(p, u * p.Tc).value, 0.0);
    // The rounded corner stays within h/4 of the clamp and is continuous at both ends.
    EXPECT_NEAR(pair_weight(p, p.Tc).value, 0.1875 * kLinearCornerHalfWidth, 1e-15);
}

TEST(Mixing, FirstOrderStepIsExactOutsideItsWidthAndTendsToTheJump) {
    PotentialParams p;
    p.pair_cutoff = 2.5;  // the radii below are laid out for a 2.5 r0 cutoff
    p.mixing = MixingMode::FirstOrder;
    p.Tm = 0.5;
    for (double width : {0.2, 0.02, 1e-4}) {
        p.width = width;
        EXPECT_EQ(pair_weight(p, 0.5 - 0.51 * width).value, 1.0);
        EXPECT_EQ(pair_weight(p, 0.5 + 0.51 * width).value, 0.0);
        EXPECT_NEAR(pair_weight(p, 0.5).value, 0.5, 1e-15);
    }
    p.width = 1e-6;
    EXPECT_EQ(pair_weight(p, 0.499).value, 1.0);
    EXPECT_EQ(pair_weight(p, 0.501).value, 0.0);
}

TEST(PotentialParams, ValidationNamesTheBadParameter) {
    PotentialParams p;
    p.pair_cutoff = 2.5;  // the radii below are laid out for a 2.5 r0 cutoff
    EXPECT_NO_THROW(p.validate());
    p.pair_cutoff = 1.1;
    try {
        p.validate();
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("pair_cutoff"), std::string::npos);
    }
    p = PotentialParams{};
    p.alpha = 1.5;
    EXPECT_THROW(p.validate(), Error);
    p = PotentialParams{};
    p.Tc = 0.0;
    EXPECT_THROW(p.validate(), Error);
    EXPECT_EQ(parse_pair_form("ostermeyer"), PairForm::Ostermeyer);
    EXPECT_THROW(parse_pair_form("Ostermeyer"), Error);  // names are case-sensitive, as every enum's
    EXPECT_EQ(parse_pair_form("lj"), PairForm::LennardJones);
    EXPECT_EQ(parse_mixing_mode("first-order"), MixingMode::FirstOrder);
    EXPECT_EQ(parse_exponents("paper"), ManyBodyExponents::Paper);
    EXPECT_THROW(parse_mixing_mode("quadratic"), Error);
}

}  // namespace
}  // namespace mesotherm
