// Melting from a hot wall (examples/stefan-melting.toml) against the one-phase Stefan solution
// s(t) = 2 lambda sqrt(D t), lambda exp(lambda^2) erf(lambda) = St / sqrt(pi),
// St = c (T_w - Tm) / L, with L, Tm and D from the probe (docs/applications.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mesotherm/io/case_file.hpp"
#include "mesotherm/probe.hpp"
#include "mesotherm/simulation.hpp"
#include "support/stefan_front.hpp"

namespace mesotherm {
namespace {

using testing::fit_root_time;
using testing::front_position;
using testing::layers_along;
using testing::stefan_lambda;

const std::string example = std::string(MESOTHERM_SOURCE_DIR) + "/examples/stefan-melting.toml";

TEST(StefanMelting, FrontFollowsTheOnePhaseStefanLaw) {
    const Case c = load_case(example);
    const System system = build_system(c);
    const int dim = c.system.dimension;
    const MeltingProperties melting = probe_melting(c.potential, dim);
    const ThermalProperties thermal = probe_thermal(c.model.heat, c.potential.r0, dim, melting.spacing);
    const double T_wall = c.groups.at(0).condition.temperature;
    const double stefan_number = c.model.heat.capacity * (T_wall - melting.temperature) / melting.latent_heat;
    const double lambda = stefan_lambda(stefan_number);
    const double law = 2.0 * lambda * std::sqrt(thermal.diffusivity);  // s = law * sqrt(t)

    const std::vector<std::vector<int>> rows = layers_along(system.positions(), 1);
    const int wall_rows = 2;
    Simulation simulation(system, c.model, c.integrator);
    std::vector<double> times, s;
    for (double t = 2.0; t <= c.run.t_end + 1e-9; t += 2.0) {
        simulation.advance_to(t);
        times.push_back(t);
        s.push_back(front_position(rows, wall_rows, 1, simulation.positions(), simulation.temperatures(),
                                   melting.temperature));
        ASSERT_TRUE(std::isfinite(s.back())) << "no front at t = " << t;
    }
    // Least squares s = s0 + B sqrt(t): s0 takes the discrete wall's offset (about half a row).
    const testing::RootTimeFit fit = fit_root_time(times, s);
    const double slope = fit.slope, offset = fit.offset;
    const double tolerance = 0.05;
    std::printf("Stefan law: s = 2 lambda sqrt(D t), L = %.6f, Tm = %.4f, D = %.6f, St = %.4f, lambda = %.6f\n",
                melting.latent_heat, melting.temperature, thermal.diffusivity, stefan_number, lambda);
    std::printf("measured s = %.3f + %.4f sqrt(t) over t = 2..%g; law slope 2 lambda sqrt(D) = %.4f; "
                "ratio %.4f (tolerance %.0f%%); front at t_end %.2f r0\n",
                offset, slope, c.run.t_end, law, slope / law, 100 * tolerance, s.back());
    EXPECT_NEAR(slope / law, 1.0, tolerance);
    EXPECT_LT(std::abs(offset), system.dim() == 2 ? 0.87 : 1.0);  // within one row of the wall
    EXPECT_GT(s.back(), 10.0);  // the front crossed many rows: not a one-row staircase
}

}  // namespace
}  // namespace mesotherm
