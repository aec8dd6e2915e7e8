// Melting from a hot wall in 3D (examples/stefan-melting-3d.toml, an fcc slab) against the
// one-phase Stefan solution s(t) = 2 lambda sqrt(D t), lambda exp(lambda^2) erf(lambda) =
// St / sqrt(pi), St = c (T_w - Tm) / L, with L, Tm and D from the probe of the 3D case
// (docs/applications.md, "Melting in 3D").
//
// Law: L = 1.7563 per particle, Tm = 0.45, D = 4.3622 (probe), T_w = 1.0: St = 0.3132,
// lambda = 0.37721, s = 1.5757 sqrt(t). Measured (t = 1, 2, ..., 12, 28 s in Release):
// s = 0.175 + 1.5564 sqrt(t), 0.988 of the law; tolerance 5% (as in 2D), the fit's offset under
// one layer (0.69 r0) and the front past 7 layers at t = 12 (5.55 r0). It fails with the paper
// closure (no latent heat: the whole slab is above Tm by t = 1, "no front"), and it would if the
// window reached into the liquid's collapse after t ~ 14 (the front stalls: the fit to t = 30
// gives 0.80 of the law).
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

const std::string example = std::string(MESOTHERM_SOURCE_DIR) + "/examples/stefan-melting-3d.toml";

TEST(StefanMelting3D, FrontFollowsTheOnePhaseStefanLaw) {
    const Case c = load_case(example);
    ASSERT_EQ(c.system.dimension, 3);
    const System system = build_system(c);
    const MeltingProperties melting = probe_melting(c.potential, 3);
    const ThermalProperties thermal = probe_thermal(c.model.heat, c.potential.r0, 3, melting.spacing);
    const double T_wall = c.groups.at(0).condition.temperature;
    const double stefan_number = c.model.heat.capacity * (T_wall - melting.temperature) / melting.latent_heat;
    const double lambda = stefan_lambda(stefan_number);
    const double law = 2.0 * lambda * std::sqrt(thermal.diffusivity);  // s = law * sqrt(t)

    const int height_axis = 2;  // (001) layers, a / sqrt 2 apart along z
    const std::vector<std::vector<int>> layers = layers_along(system.positions(), height_axis);
    const int wall_layers = 2;
    Simulation simulation(system, c.model, c.integrator);
    std::vector<double> times, s;
    for (double t = c.run.output_interval; t <= c.run.t_end + 1e-9; t += c.run.output_interval) {
        simulation.advance_to(t);
        times.push_back(t);
        s.push_back(front_position(layers, wall_layers, height_axis, simulation.positions(),
                                   simulation.temperatures(), melting.temperature));
        ASSERT_TRUE(std::isfinite(s.back())) << "no front at t = " << t;
    }
    // Least squares s = s0 + B sqrt(t): s0 takes the discrete wall's offset (under one layer).
    const testing::RootTimeFit fit = fit_root_time(times, s);
    const double tolerance = 0.05;
    std::printf("3D Stefan law: s = 2 lambda sqrt(D t), L = %.6f, Tm = %.4f, D = %.6f, St = %.4f, lambda = %.6f\n",
                melting.latent_heat, melting.temperature, thermal.diffusivity, stefan_number, lambda);
    std::printf("measured s = %.3f + %.4f sqrt(t) over t = %g..%g; law slope 2 lambda sqrt(D) = %.4f; "
                "ratio %.4f (tolerance %.0f%%); front at t_end %.2f r0\n",
                fit.offset, fit.slope, times.front(), c.run.t_end, law, fit.slope / law, 100 * tolerance, s.back());
    EXPECT_NEAR(fit.slope / law, 1.0, tolerance)
        << "one-phase Stefan: measured s = " << fit.offset << " + " << fit.slope << " sqrt(t), the law's slope "
        << "2 lambda sqrt(D) = " << law << " (St = " << stefan_number << ", lambda = " << lambda
        << "); tolerance " << 100 * tolerance << "%";
    const double layer = melting.spacing / std::sqrt(2.0);
    EXPECT_LT(std::abs(fit.offset), layer) << "the fit's offset is more than one layer from the wall";
    EXPECT_GT(s.back(), 7.0 * layer) << "the front crossed fewer than 7 layers";
}

}  // namespace
}  // namespace mesotherm
