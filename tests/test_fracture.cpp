// Plastic deformation and fracture of a notched bar (examples/notched-bar.toml, docs/applications.md
// "Plastic deformation and fracture"), on a shorter bar of the same shape so that three
// temperatures run in a few seconds: the bar is pulled apart by its two held end groups at a
// constant strain rate; the stress is the end groups' reaction force (the run's observables)
// over the cross-section, the strain the grips' separation over the free length. Checked: the
// small-strain slope against the probe's 2D Young's modulus E = 4 K G / (K + G), the force
// falling to near zero after its peak (the crack runs through), and the peak stress falling as
// T rises towards the model's melting point. The Griffith estimate is printed beside it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "mesotherm/io/case_file.hpp"
#include "mesotherm/observables.hpp"
#include "mesotherm/probe.hpp"
#include "mesotherm/simulation.hpp"

namespace mesotherm {
namespace {

// The reduced bar: 24 r0 x 8 r0, a disc notch of radius 2 on the top edge (the example's a / W
// = 1/4), grips 2 r0 long at each end pulled at +-grip_speed. The bar starts in the stretching
// flow along x (no start-up wave) but without its Poisson contraction: it first responds in
// uniaxial strain (modulus K + G, 1.15 E), and the contraction takes a few transverse sound
// transits W / c ~ 1 to develop. So the elastic slope is measured on a slow pull (strain rate
// 0.002, 1.5% strain in 7.5 time units) and the fracture on a fast one (0.02: the grips at 2.2%
// of the longitudinal sound speed 8.9, the peak after ~8 time units, several sound transits).
constexpr double bar_length = 24.0, bar_width = 8.0, notch_depth = 2.0, grip_length = 2.0;
constexpr double slow_grip_speed = 0.02, fast_grip_speed = 0.2;

/// The case text: the example's physics, the bar cut into 2 r0 slices each starting at the
/// homogeneous stretching flow of its centre (as examples/notched-bar.toml).
std::string notched_bar_case(double temperature, double grip_speed, double notch_radius = notch_depth) {
    const double free_length = bar_length - 2.0 * grip_length;
    const double rate = 2.0 * grip_speed / free_length;
    std::string text = "[system]\nbox = {lo = [-6.0, -4.0], hi = [30.0, 12.0]}\nboundary = [\"free\", \"free\"]\n"
                       "temperature = " + std::to_string(temperature) + "\n"
                       "[potential]\npair = \"lj\"\nkernel_radius = 2.0\nexponents = \"calibrated\"\n"
                       "mixing = \"linear\"\nTc = 0.9\n"
                       "[dissipation]\neta = 0.5\nzeta = 0.5\nradius = 2.0\nweight = \"potential\"\n"
                       "[heat]\ncapacity = 1.0\nconductivity = 2.0\nradius = 1.5\nheating = \"local\"\n"
                       "[integrator]\nmethod = \"cvode-bdf\"\nrtol = 1e-5\n"
                       "atol = {position = 1e-7, velocity = 1e-7, temperature = 1e-7}\n";
    const double mid = 0.5 * bar_length;
    for (double lo = 0.0; lo < bar_length - 1e-9; lo += 2.0) {
        const double centre = lo + 1.0;
        const double v = std::clamp(rate * (centre - mid), -grip_speed, grip_speed);
        char body[512];
        if (notch_radius <= 0.0)
            std::snprintf(body, sizeof body,
                          "[[body]]\nname = \"slice%02d\"\nlattice = \"hex\"\n"
                          "shape = {kind = \"box\", lo = [%g, 0.0], hi = [%g, %g]}\nvelocity = [%.9g, 0.0]\n",
                          static_cast<int>(lo / 2.0), lo, lo + 2.0, bar_width, v);
        else std::snprintf(body, sizeof body,
                      "[[body]]\nname = \"slice%02d\"\nlattice = \"hex\"\n"
                      "shape = {kind = \"difference\", of = [{kind = \"box\", lo = [%g, 0.0], hi = [%g, %g]}, "
                      "{kind = \"disc\", center = [%g, %g], radius = %g}]}\nvelocity = [%.9g, 0.0]\n",
                      static_cast<int>(lo / 2.0), lo, lo + 2.0, bar_width, mid, bar_width, notch_radius, v);
        text += body;
    }
    char groups[256];
    std::snprintf(groups, sizeof groups,
                  "[[group]]\nname = \"left\"\nregion = {hi = [%g, inf]}\nvelocity = [%g, 0.0]\n"
                  "[[group]]\nname = \"right\"\nregion = {lo = [%g, -inf]}\nvelocity = [%g, 0.0]\n",
                  grip_length, -grip_speed, bar_length - grip_length, grip_speed);
    return text + groups;
}

/// One pull: strain and stress at every sample, until the stress has fallen below a tenth
/// of its peak (the bar is in two) or t_max.
struct Pull {
    std::vector<double> strain, stress;
    double young = 0.0;           // probe: E = 4 K G / (K + G) at the run's T (2D, plane stress)
    double bulk = 0.0, shear = 0.0;  // the probe's K and G it came from
    double cross_section = 0.0;   // rows x row spacing (the hex area per particle over r0)
    double peak() const { return *std::max_element(stress.begin(), stress.end()); }
    std::size_t peak_index() const { return std::max_element(stress.begin(), stress.end()) - stress.begin(); }
};

Pull pull(double temperature, double grip_speed, double dt, double t_max, double notch_radius = notch_depth) {
    const Case c = parse_case(notched_bar_case(temperature, grip_speed, notch_radius), "notched-bar-test.toml");
    const System system = build_system(c);
    const ProbeResult probe = probe_potential(c.potential, 2, temperature);
    Pull out;
    out.bulk = probe.bulk_mix;
    out.shear = probe.shear_mix;
    out.young = 4.0 * probe.bulk_mix * probe.shear_mix / (probe.bulk_mix + probe.shear_mix);

    // Free length: between the grips' innermost particles. Cross-section: the number of rows
    // (one site of each in 0.5 <= x < 1.5, the sites 1 r0 apart along a row) times their spacing.
    const Matrix& x0 = system.positions();
    double left_edge = -1e9, right_edge = 1e9;
    int rows = 0;
    for (int i = 0; i < x0.cols(); ++i) {
        if (x0(0, i) <= grip_length) left_edge = std::max(left_edge, x0(0, i));
        if (x0(0, i) >= bar_length - grip_length) right_edge = std::min(right_edge, x0(0, i));
        if (x0(0, i) >= 0.5 - 1e-6 && x0(0, i) < 1.5 - 1e-6) ++rows;
    }
    const double free_length = right_edge - left_edge;
    out.cross_section = rows * std::sqrt(3.0) / 2.0;

    Simulation simulation(system, c.model, c.integrator);
    RunObservables observables(simulation.model(), {});
    observables.start(simulation.model(), 0.0, simulation.state());
    for (double t = dt; t <= t_max + 1e-9; t += dt) {
        simulation.advance_to(t);
        const auto values = observables.values(simulation.model(), t, simulation.state());
        // The bar pulls each grip inwards: the load on the right one is along -x, on the left +x.
        const double force = 0.5 * (values.at("left.force_x") - values.at("right.force_x"));
        out.strain.push_back(2.0 * grip_speed * t / free_length);
        out.stress.push_back(force / out.cross_section);
        if (out.stress.back() < 0.1 * out.peak() && out.peak() > 0.0) break;
    }
    return out;
}

/// The small-strain slope: least squares stress = s0 + E eps + b eps^2 over eps <= eps_max (the
/// quadratic takes the pair's softening: the LJ bond stiffness falls by ~15% per percent of
/// stretch; s0 the surface stress of the free edges and the offset the start leaves).
double elastic_slope(const Pull& p, double eps_max) {
    std::size_t n = 0;
    while (n < p.strain.size() && p.strain[n] <= eps_max) ++n;
    Eigen::MatrixXd A(n, 3);
    Eigen::VectorXd b(n);
    for (std::size_t k = 0; k < n; ++k) {
        A.row(k) << 1.0, p.strain[k], p.strain[k] * p.strain[k];
        b[k] = p.stress[k];
    }
    return A.colPivHouseholderQr().solve(b)[1];
}

/// The stiffness an edge notch of depth a takes from a strip of width W and free length L
/// (2D, per unit thickness): the energy release rate K^2 / E = (P^2 / 2) dC/da with K = F
/// sigma sqrt(pi a) gives Delta C = pi F^2 a^2 / (E W^2) for a constant F; over the bar's
/// C0 = L / (E W), the notched slope is 1 / (1 + pi F^2 a^2 / (W L)) of the plain one.
double notched_stiffness_ratio(double F) {
    const double free_length = bar_length - 2.0 * grip_length;
    return 1.0 / (1.0 + M_PI * F * F * notch_depth * notch_depth / (bar_width * free_length));
}

TEST(Fracture, NotchedBarIsElasticThenBreaksAndWeakensWithTemperature) {
    const double temperatures[] = {0.05, 0.2, 0.4};
    const SurfaceEnergy gamma =
        probe_surface_energy(parse_case(notched_bar_case(0.05, fast_grip_speed), "bar").potential, 2);
    // The edge-crack factor F(a/W) runs from 1.12 (a shallow crack) to ~1.5 at a / W = 1/4 with
    // ends free to turn (Tada's handbook); grips held in line lie between, so the band is the law.
    const double stiff_bound = notched_stiffness_ratio(1.12), soft_bound = notched_stiffness_ratio(1.5);
    double last_peak = INFINITY;
    for (double T : temperatures) {
        const Pull p = pull(T, fast_grip_speed, 0.1, 20.0);
        const double plain = elastic_slope(pull(T, slow_grip_speed, 0.25, 7.5, 0.0), 0.015);
        const double notched = elastic_slope(pull(T, slow_grip_speed, 0.25, 7.5), 0.015);
        const std::size_t peak_at = p.peak_index();
        // Griffith (2D, a crack of depth a): sigma_f = sqrt(2 E gamma / (pi a)), gamma the pair
        // solid's surface energy times the pair weight alpha = 1 - T / Tc (the many-body liquid
        // has none, docs/applications.md "Sintering of two grains"). Printed, not asserted: the
        // notch is a blunt disc in a narrow strip, not a sharp crack in a wide plate.
        const double alpha = 1.0 - T / 0.9;
        const double griffith = std::sqrt(2.0 * p.young * alpha * gamma.energy / (M_PI * notch_depth));
        // Plain bar against E, tolerance 10%: its two surface rows are 2 of 9 and do not have the
        // bulk's neighbourhood (softer where the many-body term weighs more), and the grips hold
        // the Poisson contraction next to them (stiffer, towards K + G = 1.1-1.15 E over ~W/2).
        const double plain_tolerance = 0.10;
        // Notched over plain: inside [soft_bound, stiff_bound], widened by 3% for the fit (the
        // quadratic fit of the same curve over 1% or 1.5% of strain differs by about that).
        const double band_tolerance = 0.03;
        std::printf("T = %.2f: law E = 4KG/(K+G) = %.3f (probe, K = %.3f, G = %.3f); plain bar slope %.3f, ratio "
                    "%.3f (tolerance %.0f%%); notched / plain %.3f, notch law %.3f..%.3f (F = 1.5..1.12, "
                    "tolerance %.0f%%)\n",
                    T, p.young, p.bulk, p.shear, plain, plain / p.young, 100 * plain_tolerance, notched / plain,
                    soft_bound, stiff_bound, 100 * band_tolerance);
        std::printf("T = %.2f: peak stress %.3f at strain %.4f; Griffith sqrt(2 E alpha gamma / (pi a)) = %.3f, "
                    "peak / Griffith %.2f; stress %.3f (under a tenth of the peak: broken) at strain %.4f\n",
                    T, p.peak(), p.strain[peak_at], griffith, p.peak() / griffith, p.stress.back(), p.strain.back());
        EXPECT_NEAR(plain / p.young, 1.0, plain_tolerance) << "T = " << T;
        EXPECT_GT(notched / plain, soft_bound * (1.0 - band_tolerance)) << "T = " << T;
        EXPECT_LT(notched / plain, stiff_bound * (1.0 + band_tolerance)) << "T = " << T;
        // Fracture: after the peak the force falls to a tenth of it (the crack runs through).
        EXPECT_LT(p.stress.back(), 0.1 * p.peak()) << "no fracture by strain " << p.strain.back() << " at T = " << T;
        EXPECT_GT(p.strain.back(), p.strain[peak_at]) << "T = " << T;
        // The peak stress falls as T rises (the shear modulus and surface energy go as alpha).
        EXPECT_LT(p.peak(), last_peak) << "T = " << T;
        last_peak = p.peak();
    }
}

}  // namespace
}  // namespace mesotherm
