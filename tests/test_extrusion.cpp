// Extrusion through a die (examples/extrusion.toml, docs/applications.md "Extrusion through a
// die"): a 2D viscous billet (the many-body liquid, alpha = 0) pushed by a held piston through a
// die built of held particles (no-slip walls). Checked: the mass flux through planes at the die's
// entry and in the die equals, particle for particle, the mass that left the region behind them;
// the throughput is the piston's swept area and linear in the pressure (three speeds); and the die's resistance dp / Q lies in plane Poiseuille's band
// 12 eta_s L / h^3, h between the limits where the no-slip plane can be; and that the profile
// across the die is nearly a plug (the held walls slip), not Poiseuille's parabola.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/probe.hpp"
#include "mesotherm/run.hpp"
#include "mesotherm/simulation.hpp"
#include "support/test_files.hpp"

namespace mesotherm {
namespace {

const std::string example = std::string(MESOTHERM_SOURCE_DIR) + "/examples/extrusion.toml";
// The reduced run: the pressure's transient (the billet's compressibility against the die's
// resistance, A R / K ~ 8 tau) is over by t ~ 20; the window t = 20..40 is steady flow.
const double t_end = 40.0, window_start = 20.0;
const double entry_plane = 20.0, die_plane = 24.0;   // the example's `die_entry` and `die_flux` planes
const double die_entrance = 20.0, die_exit = 28.0;   // the die's channel, x = 20 .. 28
const double chamber_width = 13.0;                   // the container's no-slip width (wall rows 13.86 apart)

struct ExtrusionRun {
    double pressure = 0.0;          // mean piston force / chamber width over the window
    double mass_rate = 0.0;         // mass through die_flux over the window, per time
    double entry_flux = 0.0, die_flux = 0.0;        // the planes' totals at t_end
    double left_entry = 0.0, left_die = 0.0;        // particles that left x < plane, from the frames
    double wall_gap = 0.0;          // distance between the die's two wall rows (particle centres)
    double row_spacing = 0.0;
    double eta_s = 0.0, density = 0.0;
    double wall_row_speed = 0.0;    // mean v_x of the billet's rows next to the die's walls, over the die's mean
};

double value_at(const H5mdObservable& s, double time) {
    for (std::size_t k = 0; k < s.times.size(); ++k)
        if (std::abs(s.times[k] - time) < 1e-9) return s.values[k];
    throw Error("no observable entry at t = " + std::to_string(time));
}

double mean_after(const H5mdObservable& s, double from) {
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < s.times.size(); ++k)
        if (s.times[k] >= from - 1e-9) sum += s.values[k], ++n;
    return sum / n;
}

int count_behind(const Matrix& x, double plane) {
    int n = 0;
    for (Eigen::Index i = 0; i < x.cols(); ++i) n += x(0, i) < plane ? 1 : 0;
    return n;
}

// The example with its piston's speed replaced by @p speed, to t_end.
ExtrusionRun run_at(double speed, const std::string& stem) {
    const std::string text =
        testing::case_text_with(example, "velocity = [0.04, 0.0]", "velocity = [" + std::to_string(speed) + ", 0.0]");
    Case c = parse_case(text, example);
    c.run.t_end = t_end;
    c.run.output = (testing::process_scratch("extrusion-") / (stem + ".h5")).string();
    c.run.checkpoint.clear();
    Simulation sim(build_system(c), c.model, c.integrator);
    run_simulation(sim, c.run, c.run_text);

    ExtrusionRun run;
    const H5mdReader reader(c.run.output);
    run.pressure = -mean_after(reader.observable("piston.force_x"), window_start) / chamber_width;
    const H5mdObservable flux = reader.observable("die_flux");
    run.mass_rate = (flux.values.back() - value_at(flux, window_start)) / (t_end - window_start);
    run.entry_flux = reader.observable("die_entry").values.back();
    run.die_flux = reader.observable("die_flux").values.back();
    const H5mdFrame first = reader.read_frame(0), last = reader.read_frame(-1);
    // Held walls do not move, so they cancel: the difference counts the billet's particles.
    run.left_entry = count_behind(first.positions, entry_plane) - count_behind(last.positions, entry_plane);
    run.left_die = count_behind(first.positions, die_plane) - count_behind(last.positions, die_plane);
    // The die's wall rows: the held particles (unmoved) inside the die's x range nearest its axis.
    double below = -1e9, above = 1e9;
    const double axis = 8.5;
    for (Eigen::Index i = 0; i < first.positions.cols(); ++i) {
        const double x = first.positions(0, i), y = first.positions(1, i);
        if (x < die_entrance + 1 || x > die_exit - 1 || last.positions(0, i) != x) continue;
        if (y < axis) below = std::max(below, y); else above = std::min(above, y);
    }
    run.wall_gap = above - below;
    // The profile across the die (x = 22..26, frames from t = 30): the billet's outer rows, within
    // 1.3 of a wall row (the first liquid row sits 0.87 from it), against all of them.
    double outer = 0, all = 0;
    int n_outer = 0, n_all = 0;
    for (std::int64_t k = 0; k < reader.frame_count(); ++k) {
        const H5mdFrame frame = reader.read_frame(k);
        if (frame.time < 30.0 - 1e-9) continue;
        for (Eigen::Index i = 0; i < frame.positions.cols(); ++i) {
            const double x = frame.positions(0, i), y = frame.positions(1, i), vx = frame.velocities(0, i);
            if (x < 22.0 || x > 26.0 || y < below || y > above || last.positions(0, i) == first.positions(0, i)) continue;
            all += vx, ++n_all;
            if (y - below < 1.3 || above - y < 1.3) outer += vx, ++n_outer;
        }
    }
    run.wall_row_speed = (outer / n_outer) / (all / n_all);
    run.row_spacing = std::sqrt(3.0) / 2.0 * c.potential.r0;
    run.eta_s = probe_viscosity(c.potential, c.model.dissipation, 2, c.system.temperature, c.system.mass).shear;
    run.density = c.system.mass / (std::sqrt(3.0) / 2.0 * c.potential.r0 * c.potential.r0);
    return run;
}

double poiseuille_resistance(double eta_s, double length, double gap) {
    return 12.0 * eta_s * length / (gap * gap * gap);   // dp / Q per unit depth, plane Poiseuille
}

TEST(Extrusion, MassIsConservedThroughputIsLinearAndTheDieSlipsPastPoiseuille) {
    const double speeds[3] = {0.02, 0.04, 0.08};
    const ExtrusionRun runs[3] = {run_at(speeds[0], "slow"), run_at(speeds[1], "middle"), run_at(speeds[2], "fast")};
    const ExtrusionRun& slow = runs[0];
    const ExtrusionRun& fast = runs[2];

    double q[3], p[3];
    for (int k = 0; k < 3; ++k) {
        const ExtrusionRun& run = runs[k];
        std::printf("v = %.2f: mass through x = %g: %g (left x < %g: %g); through x = %g: %g (left: %g)\n", speeds[k],
                    entry_plane, run.entry_flux, entry_plane, run.left_entry, die_plane, run.die_flux, run.left_die);
        EXPECT_EQ(run.entry_flux, run.left_entry);   // exact: both count particles
        EXPECT_EQ(run.die_flux, run.left_die);
        EXPECT_GT(run.die_flux, 5.0);                // the billet did flow through the die
        q[k] = run.mass_rate / run.density;
        p[k] = run.pressure;
        // Steady and incompressible: the throughput is the piston's swept area per time. The
        // window's count is an integer: tolerance 1.5 particles over the window.
        const double swept = speeds[k] * chamber_width;
        const double tolerance = 1.5 / (run.density * (t_end - window_start));
        std::printf("v = %.2f: p = %.4f, Q = %.4f (piston sweeps %.4f, tolerance %.4f)\n", speeds[k], p[k], q[k],
                    swept, tolerance);
        EXPECT_NEAR(q[k], swept, tolerance);
    }
    // Linear viscous flow: p = p0 + R Q. The middle speed's pressure lies on the line through the
    // outer two within 3% (the pressure's scatter over the window is ~1-2%).
    const double line = p[0] + (p[2] - p[0]) * (speeds[1] - speeds[0]) / (speeds[2] - speeds[0]);
    std::printf("linear: p(0.04) = %.4f, on the line through the others %.4f (tolerance 3%%); intercept p0 = %.4f\n",
                p[1], line, p[0] - (p[2] - p[0]) / (speeds[2] - speeds[0]) * speeds[0]);
    EXPECT_NEAR(p[1] / line, 1.0, 0.03);

    // The die against plane Poiseuille: the no-slip plane lies between the wall's row of
    // particle centres (h = wall gap) and the billet's last row (h = gap - 2 rows); half a row
    // from the wall (h = gap - 1 row) is the law's nominal value. The measured resistance also
    // carries the chamber's own (h = 13: 7% of the die's), the entrance's and the piston's
    // sliding against the walls, all positive: it may lie above the band's upper end only by them.
    const double measured = (fast.pressure - slow.pressure) / (q[2] - q[0]);
    const double length = die_exit - die_entrance;
    const double nominal = poiseuille_resistance(slow.eta_s, length, slow.wall_gap - slow.row_spacing);
    const double low = poiseuille_resistance(slow.eta_s, length, slow.wall_gap);
    const double high = poiseuille_resistance(slow.eta_s, length, slow.wall_gap - 2 * slow.row_spacing);
    const double effective_gap = std::cbrt(12.0 * slow.eta_s * length / measured);
    std::printf("law dp / Q = 12 eta_s L / h^3, eta_s = %.4f (probe), L = %g, wall gap %.4f: nominal "
                "(h = %.4f) %.4f, band %.4f .. %.4f; measured %.4f (%.3f of nominal, effective h = %.3f)\n",
                slow.eta_s, length, slow.wall_gap, slow.wall_gap - slow.row_spacing, nominal, low, high, measured,
                measured / nominal, effective_gap);
    EXPECT_GT(measured, low);
    EXPECT_LT(measured, 1.3 * high);

    // ... but not by Poiseuille's mechanism: the held walls slip. With no slip half a row outside
    // the billet's outer rows (s = row / 2 / h), Poiseuille's 6 s (1 - s) has them at 0.40 of the
    // mean; they move at about 0.9 of it (the liquid row slides over the wall's row with only the
    // dissipative drag: V*(n) does not resist a slide). Asserted as the model's behaviour, so that
    // a change that makes the walls no-slip shows here (and docs/applications.md must follow).
    const double s_outer = 0.5 * slow.row_spacing / (slow.wall_gap - slow.row_spacing);
    for (int k = 0; k < 3; ++k) {
        std::printf("v = %.2f: the outer rows' speed over the die's mean %.3f; Poiseuille without slip %.3f\n",
                    speeds[k], runs[k].wall_row_speed, 6.0 * s_outer * (1.0 - s_outer));
        EXPECT_GT(runs[k].wall_row_speed, 0.6);
    }
}

}  // namespace
}  // namespace mesotherm
