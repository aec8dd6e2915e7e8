// Steady conduction through a composite wall (examples/composite-wall.toml, docs/materials.md
// "Validation: a composite wall"): a bar of material a (k = 1) and material b (k = 4) in series
// between a hot and a cold reservoir, held still. The continuum law of steady conduction:
//   q = (T_hot - T_cold) / (L_a / K_a + L_b / K_b + R_interface),
// with K the continuum conductivities of `mesotherm probe` for each material's bond
// conductivity, L measured from the reservoirs' inner rows to the interface (midway between the
// last row of a and the first of b), and R_interface = 0 for the series mean 2 k_a k_b / (k_a +
// k_b) of a bond between the two: such a bond is a half-bond of a in series with a half-bond of
// b. The profile is linear in each material, with slopes -q / K, in the ratio K_b / K_a.
//
// On a perfect lattice with nearest-neighbour conduction the discrete steady state is exactly
// that piecewise-linear profile, so the law holds to the solver's tolerance: measured (Release,
// 0.4 s), the flux is the law's to 1.3e-9, the interface resistance 6e-12 of the wall's, every
// row on the profile to 1.4e-10 of dT. The tolerance, 0.1% of the flux, the slopes, the profile
// and the wall's resistance, is far above that and far below what the arithmetic mean
// (k_a + k_b) / 2 gives: an interface bond of 2.5 instead of 1.6, R_interface = -0.1125 of the
// wall's 9.5625 per unit width; tried (bond_conductivity changed, then restored), the flux was
// 1.0119 of the law, R_interface -1.19% of the wall's, rows 0.87% of dT off: four checks fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/probe.hpp"
#include "mesotherm/run.hpp"
#include "mesotherm/simulation.hpp"
#include "support/stefan_front.hpp"
#include "support/test_files.hpp"

namespace mesotherm {
namespace {

const std::string example = std::string(MESOTHERM_SOURCE_DIR) + "/examples/composite-wall.toml";
const double tolerance = 1e-3;  // relative, on the flux, the slopes and the interface resistance

const GroupCondition& group_named(const Case& c, const std::string& name) {
    for (const GroupSpec& g : c.groups)
        if (g.condition.group == name) return g.condition;
    throw Error("composite-wall.toml has no group '" + name + "'");
}

const MaterialCaseSpec& material_named(const Case& c, const std::string& name) {
    for (const MaterialCaseSpec& m : c.materials)
        if (m.material.name == name) return m;
    throw Error("composite-wall.toml has no material '" + name + "'");
}

// The continuum conductivity K of `mesotherm probe` when the case's bond conductivity is @p k:
// the probe reports the default material, so a material is probed by giving the case its value.
double probed_conductivity(const Case& c, double k) {
    HeatParams heat = c.model.heat;
    heat.conductivity = k;
    const double spacing = probe_potential(c.potential, c.system.dimension, 0.0).spacing;
    return probe_thermal(heat, c.potential.r0, c.system.dimension, spacing).conductivity;
}

TEST(CompositeWall, ProbedConductivityIsLinearInTheBondConductivity) {
    const Case c = load_case(example);
    // The probe's K is the lattice's at its zero-pressure spacing: the bodies are built at it.
    const double spacing = probe_potential(c.potential, c.system.dimension, 0.0).spacing;
    for (const BodyCaseSpec& body : c.bodies)
        EXPECT_NEAR(body.body.spacing, spacing, 1e-9) << "body '" << body.body.name << "' is not at the probe's spacing";
    const double unit = probed_conductivity(c, 1.0);
    EXPECT_NEAR(unit, std::sqrt(3.0), 1e-12);  // hex, nearest neighbours: K = sqrt(3) kappa Psi(r0), Psi(r0) = 1
    for (double k : {0.25, 1.0, 4.0, 10.0})
        EXPECT_NEAR(probed_conductivity(c, k), k * unit, 1e-12 * k) << "K is not linear in kappa at kappa = " << k;
}

// Heights of the lattice's rows (along y) and their mean temperatures.
struct Profile {
    std::vector<double> y, T;
};

Profile row_profile(const std::vector<std::vector<int>>& rows, const Matrix& x, const Vector& T) {
    Profile p;
    for (const std::vector<int>& row : rows) {
        double sum_y = 0.0, sum_T = 0.0;
        for (int i : row) sum_y += x(1, i), sum_T += T[i];
        p.y.push_back(sum_y / row.size());
        p.T.push_back(sum_T / row.size());
    }
    return p;
}

struct Line {
    double offset = 0.0, slope = 0.0;
    double at(double y) const { return offset + slope * y; }
};

// Least-squares T = offset + slope y over the rows with lo < y < hi.
Line fit_rows(const Profile& p, double lo, double hi) {
    double n = 0, sy = 0, sT = 0, syy = 0, syT = 0;
    for (std::size_t k = 0; k < p.y.size(); ++k) {
        if (p.y[k] <= lo || p.y[k] >= hi) continue;
        n += 1, sy += p.y[k], sT += p.T[k], syy += p.y[k] * p.y[k], syT += p.y[k] * p.T[k];
    }
    Line line;
    line.slope = (n * syT - sy * sT) / (n * syy - sy * sy);
    line.offset = (sT - line.slope * sy) / n;
    return line;
}

double max_y(const System& s, const std::string& group) {
    double y = -1e300;
    for (int i : s.group(group).members) y = std::max(y, s.positions()(1, i));
    return y;
}

double min_y(const System& s, const std::string& group) {
    double y = 1e300;
    for (int i : s.group(group).members) y = std::min(y, s.positions()(1, i));
    return y;
}

// Rate of an observable over its last frame interval: the steady value of a cumulative one.
double last_rate(const H5mdObservable& series) {
    const std::size_t n = series.values.size();
    return (series.values[n - 1] - series.values[n - 2]) / (series.times[n - 1] - series.times[n - 2]);
}

TEST(CompositeWall, SteadyFluxAndProfileFollowTheSeriesLaw) {
    Case c = load_case(example);
    c.run.output = (testing::process_scratch("composite-wall-") / "wall.h5").string();
    c.run.checkpoint.clear();
    const System system = build_system(c);
    const Matrix& x0 = system.positions();
    const double width = system.box().length(0);  // the bar's cross-section (periodic along x)

    const double T_hot = group_named(c, "hot").temperature, T_cold = group_named(c, "cold").temperature;
    const double y_hot = max_y(system, "hot"), y_cold = min_y(system, "cold");  // the reservoirs' inner rows
    const double y_interface = 0.5 * (max_y(system, "a") + min_y(system, "b"));
    const double L_a = y_interface - y_hot, L_b = y_cold - y_interface;
    const double K_a = probed_conductivity(c, material_named(c, "a").material.conductivity);
    const double K_b = probed_conductivity(c, material_named(c, "b").material.conductivity);
    const double resistance = L_a / K_a + L_b / K_b;  // of the wall per unit width, R_interface = 0
    const double q_law = (T_hot - T_cold) / resistance;
    const double T_interface_law = T_hot - q_law * L_a / K_a;

    Simulation simulation(system, c.model, c.integrator);
    run_simulation(simulation, c.run, c.run_text);
    const H5mdReader reader(c.run.output);

    // The flux from both reservoirs' heat (per unit width), and the bar no longer warming.
    const double q_cold = last_rate(reader.observable("cold.heat")) / width;
    const double q_hot = -last_rate(reader.observable("hot.heat")) / width;
    const double bar_rate = last_rate(reader.observable("bar.heat")) / width;

    // The profile: linear fits to the free rows of each material.
    const Profile p = row_profile(testing::layers_along(x0, 1), simulation.positions(), simulation.temperatures());
    const Line fit_a = fit_rows(p, y_hot, y_interface), fit_b = fit_rows(p, y_interface, y_cold);
    const double jump = fit_a.at(y_interface) - fit_b.at(y_interface);  // = q R_interface
    const double r_interface = jump / q_cold;
    double profile_error = 0.0;  // largest row deviation from the law's profile, in units of T_hot - T_cold
    for (std::size_t k = 0; k < p.y.size(); ++k) {
        if (p.y[k] <= y_hot || p.y[k] >= y_cold) continue;
        const double law = p.y[k] < y_interface ? T_hot - q_law * (p.y[k] - y_hot) / K_a
                                                : T_interface_law - q_law * (p.y[k] - y_interface) / K_b;
        profile_error = std::max(profile_error, std::abs(p.T[k] - law) / (T_hot - T_cold));
    }

    std::printf("composite wall: K_a = %.6f, K_b = %.6f, L_a = %.4f, L_b = %.4f, law q = %.8f\n", K_a, K_b, L_a, L_b,
                q_law);
    std::printf("measured q: cold %.8f (%.2e of the law), hot %.8f; bar warming %.1e; slopes %.6f, %.6f (law %.6f, "
                "%.6f), ratio %.6f (law %.6f); R_interface %.2e of the wall's; profile within %.1e of dT "
                "(tolerance %.1e)\n",
                q_cold, q_cold / q_law - 1.0, q_hot, bar_rate, fit_a.slope, fit_b.slope, -q_law / K_a, -q_law / K_b,
                fit_a.slope / fit_b.slope, K_b / K_a, r_interface / resistance, profile_error, tolerance);

    EXPECT_NEAR(bar_rate / q_law, 0.0, 1e-6) << "the bar still warms at t_end: not a steady state";
    EXPECT_NEAR(q_hot / q_cold, 1.0, 1e-6) << "the hot reservoir gives " << q_hot << ", the cold takes " << q_cold;
    EXPECT_NEAR(q_cold / q_law, 1.0, tolerance)
        << "steady flux " << q_cold << " against the law's dT / (L_a/K_a + L_b/K_b) = " << q_law;
    EXPECT_NEAR(fit_a.slope / fit_b.slope, K_b / K_a, tolerance * K_b / K_a)
        << "the profile's slopes are not in the ratio K_b / K_a";
    EXPECT_NEAR(fit_a.slope * K_a / -q_law, 1.0, tolerance) << "material a's slope is not -q / K_a";
    EXPECT_NEAR(r_interface / resistance, 0.0, tolerance)
        << "the interface adds a resistance " << r_interface << " (the wall's is " << resistance
        << "): the interface bond is not the series mean of its two half-bonds";
    EXPECT_LT(profile_error, tolerance) << "a row's temperature is off the law's piecewise-linear profile";

    // Every bit of heat the reservoirs gave is in the bar: sum c_i (T_i - T_i(0)) over its particles.
    double stored = 0.0;
    for (const std::string& name : {std::string("a"), std::string("b")}) {
        const double capacity = material_named(c, name).material.capacity;
        const std::vector<int>& bar = system.group("bar").members;
        for (int i : system.group(name).members)
            if (std::binary_search(bar.begin(), bar.end(), i))
                stored += capacity * (simulation.temperatures()[i] - system.temperatures()[i]);
    }
    const double given = -reader.observable("hot.heat").values.back() - reader.observable("cold.heat").values.back();
    std::printf("the reservoirs gave %.6f, the bar stored %.6f (%.1e apart; tolerance 1e-3)\n", given, stored,
                stored / given - 1.0);
    EXPECT_NEAR(stored / given, 1.0, 1e-3) << "the bar stored " << stored << ", the reservoirs gave " << given;
}

}  // namespace
}  // namespace mesotherm
