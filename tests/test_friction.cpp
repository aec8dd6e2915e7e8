// Friction and wear (examples/friction.toml, docs/applications.md "Friction and wear"): a slider
// held in x at v and loaded in -y on a substrate whose bottom rows are a cold reservoir. Checked
// against the energy balance W_driver = Q_reservoir + dH (the driver's work goes into heat the
// reservoir takes up and into the system's own energy), a friction coefficient that settles,
// and a contact that melts at high speed but not at low speed; worn particles are counted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/probe.hpp"
#include "mesotherm/run.hpp"
#include "mesotherm/simulation.hpp"
#include "support/test_files.hpp"

namespace mesotherm {
namespace {

const std::string example = std::string(MESOTHERM_SOURCE_DIR) + "/examples/friction.toml";
// The reduced run: long enough for the slider to settle (the load and speed are ramped on over
// t = 0..2, the normal oscillation decays by t ~ 8) and for several windows of steady sliding.
const double t_end = 16.0;

struct FrictionRun {
    std::map<std::string, H5mdObservable> series;
    EnergyFlows flows;
    double energy_change = 0.0;   // H(t_end) - H(0)
    double normal_load = 0.0;     // F_n: the driver's particles times its force per particle
    double conductivity = 0.0;    // the continuum heat conductivity k (mesotherm probe)
    double reservoir_temperature = 0.0, solidus = 0.0, liquidus = 0.0;
    int worn = 0;                 // substrate particles above the original interface at t_end
};

// The example at sliding speed @p speed (its driver's `velocity` replaced), to t_end.
FrictionRun run_at(double speed, const std::string& stem) {
    const std::string text =
        testing::case_text_with(example, "velocity = [0.1, 0.0]", "velocity = [" + std::to_string(speed) + ", 0.0]");
    Case c = parse_case(text, example);
    c.run.t_end = t_end;
    c.run.output = (testing::process_scratch("friction-") / (stem + ".h5")).string();
    c.run.checkpoint.clear();

    const System system = build_system(c);
    const Matrix x0 = system.positions();
    // The substrate's top row sits at 5 row spacings (4.33); the slider starts above 5.5.
    const double interface = 0.5 * (5.0 * std::sqrt(3.0) / 2.0 + 5.5);
    Simulation sim(system, c.model, c.integrator);
    const double h0 = sim.energy().total();
    run_simulation(sim, c.run, c.run_text);

    FrictionRun run;
    const H5mdReader reader(c.run.output);
    for (const std::string& name : reader.observable_names()) run.series[name] = reader.observable(name);
    run.flows = sim.flows();
    run.energy_change = sim.energy().total() - h0;
    const GroupCondition& driver = c.groups.at(1).condition;
    run.normal_load = -driver.force[1] * run.series.at("driver.count").values.back();
    run.conductivity = probe_thermal(c.model.heat, c.potential.r0, c.system.dimension, 1.0).conductivity;
    run.reservoir_temperature = c.groups.at(0).condition.temperature;
    run.solidus = c.potential.Tm - 0.5 * c.potential.width;
    run.liquidus = c.potential.Tm + 0.5 * c.potential.width;
    const Matrix x = sim.positions();
    for (int i = 0; i < x0.cols(); ++i)
        if (x0(1, i) < interface && x(1, i) > interface) ++run.worn;
    return run;
}

struct Window {
    double mean = 0.0, standard_error = 0.0;
};

// Mean and standard error of @p scale times an observable over the frames with t0 <= t < t1.
Window mean_over(const FrictionRun& run, const std::string& name, double t0, double t1, double scale = 1.0) {
    const H5mdObservable& series = run.series.at(name);
    std::vector<double> mu;
    for (std::size_t k = 0; k < series.times.size(); ++k)
        if (series.times[k] >= t0 - 1e-9 && series.times[k] < t1 - 1e-9) mu.push_back(scale * series.values[k]);
    Window w;
    for (double m : mu) w.mean += m / mu.size();
    double variance = 0.0;
    for (double m : mu) variance += (m - w.mean) * (m - w.mean) / (mu.size() - 1);
    w.standard_error = std::sqrt(variance / mu.size());
    return w;
}

// mu = |F_x| / F_n (the driver's F_x opposes the sliding, so it is -F_x / F_n).
Window friction_coefficient(const FrictionRun& run, double t0, double t1) {
    return mean_over(run, "driver.force_x", t0, t1, -1.0 / run.normal_load);
}

double last(const FrictionRun& run, const std::string& name) { return run.series.at(name).values.back(); }

double largest(const FrictionRun& run, const std::string& name) {
    double most = 0.0;
    for (double v : run.series.at(name).values) most = std::max(most, v);
    return most;
}

// W_driver (the holder's work on x plus the load's on y) = Q_reservoir + dH - D_closure, where
// D_closure is the energy the paper closure creates while particles cross the mixing window
// (docs/theory.md Part II section 7; the model integrates it; 0 while all stay solid).
void expect_energy_balance(const FrictionRun& run, double speed) {
    const double work = run.flows.prescribed_work + run.flows.external_work;
    const double heat = last(run, "reservoir.heat");   // into the reservoir
    const double closure = run.flows.closure_defect;
    const double defect = work - heat - (run.energy_change - closure);
    // The flows and observables are trapezoidal sums over accepted steps at rtol 1e-6: their
    // error is of the order of rtol per unit of energy moved, far below 1e-3 of the work.
    const double tolerance = 1e-3;
    std::printf("v = %.2f: law W_driver = Q_reservoir + dH - D_closure; W = %.5f, Q = %.5f (heat / work %.3f), "
                "dH = %.5f, D_closure = %.5f; defect %.2e of W (tolerance %.0e)\n",
                speed, work, heat, heat / work, run.energy_change, closure, defect / work, tolerance);
    EXPECT_GT(work, 0.0);
    EXPECT_LT(std::abs(defect), tolerance * work);
    // The reservoir's heat observable is the run's reservoir heat flow, seen from the reservoir.
    EXPECT_NEAR(heat, -run.flows.reservoir_heat, 1e-6 * work);
}

TEST(Friction, EnergyBalancesFrictionSettlesAndTheContactMeltsOnlyWhenFast) {
    const double slow = 0.1, fast = 0.5;
    const FrictionRun low = run_at(slow, "low");
    const FrictionRun high = run_at(fast, "high");

    expect_energy_balance(low, slow);
    expect_energy_balance(high, fast);

    // mu settles: its means over two later windows of steady sliding agree within three
    // standard errors of their frame-to-frame (stick-slip) scatter.
    for (const auto& [run, speed] : {std::pair{&low, slow}, std::pair{&high, fast}}) {
        const Window early = friction_coefficient(*run, 8.0, 12.0);
        const Window late = friction_coefficient(*run, 12.0, t_end + 1.0);
        const double bound = 3.0 * std::hypot(early.standard_error, late.standard_error);
        std::printf("v = %.2f: F_n = %.2f, mu(t = 8..12) = %.3f +- %.3f, mu(t = 12..%g) = %.3f +- %.3f "
                    "(settled: differ by %.3f < 3 sigma = %.3f)\n",
                    speed, run->normal_load, early.mean, early.standard_error, t_end, late.mean,
                    late.standard_error, std::abs(early.mean - late.mean), bound);
        EXPECT_GT(late.mean, 0.0);
        EXPECT_LT(std::abs(early.mean - late.mean), bound);
        // Settled under the load: the contact carries it. The driver is free in y, so the mean
        // net force on it over a window is its mass times its mean y acceleration there, which
        // is small once it rests on the substrate: within a tenth of the load.
        const Window normal = mean_over(*run, "driver.force_y", 8.0, t_end + 1.0);
        std::printf("v = %.2f: mean net normal force on the driver over t = 8..%g: %.3f +- %.3f (F_n %.2f)\n",
                    speed, t_end, normal.mean, normal.standard_error, run->normal_load);
        EXPECT_LT(std::abs(normal.mean), 0.1 * run->normal_load);
    }

    // Steady conduction: the frictional power P = mu F_n v crosses the substrate (width W = 12,
    // from its top row at 4.33 to the reservoir's top row at 0.87: h = 4 row spacings) to the
    // reservoir, so the contact sits at T_res + P h / (k W) (the slider above is adiabatic).
    const double width = 12.0, height = 4.0 * std::sqrt(3.0) / 2.0;
    const auto steady_contact = [&](const FrictionRun& run, double speed) {
        const double mu = friction_coefficient(run, 8.0, t_end + 1.0).mean;
        return run.reservoir_temperature + mu * run.normal_load * speed * height / (run.conductivity * width);
    };
    const double T_slow = steady_contact(low, slow), T_fast = steady_contact(high, fast);
    std::printf("law (steady conduction, k = %.4f from the probe): contact T = T_res + mu F_n v h / (k W): "
                "v = %.2f: %.3f, v = %.2f: %.3f; melting range %.3f .. %.3f\n",
                low.conductivity, slow, T_slow, fast, T_fast, low.solidus, low.liquidus);
    EXPECT_LT(T_slow, low.solidus);
    EXPECT_GT(T_fast, high.liquidus);
    // The slow run warms towards its steady contact temperature from below.
    EXPECT_LT(last(low, "driver.mean_temperature"), T_slow);

    // The contact layer: solid (alpha > 1/2) throughout at low speed, molten at high speed.
    std::printf("contact molten fraction: v = %.2f max %.3f (driver T %.3f); v = %.2f at t_end %.3f "
                "(driver T %.3f); Tm = 0.45\n",
                slow, largest(low, "contact_melt"), last(low, "driver.mean_temperature"), fast,
                last(high, "contact_melt"), last(high, "driver.mean_temperature"));
    EXPECT_EQ(largest(low, "contact_melt"), 0.0);
    EXPECT_GT(last(high, "contact_melt"), 0.5);

    // Wear: substrate particles carried above the original interface.
    std::printf("worn particles (substrate above the interface at t_end): v = %.2f: %d, v = %.2f: %d\n", slow,
                low.worn, fast, high.worn);
    EXPECT_EQ(low.worn, 0);
    EXPECT_GE(high.worn, low.worn);
}

}  // namespace
}  // namespace mesotherm
