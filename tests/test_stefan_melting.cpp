// Melting from a hot wall (examples/stefan-melting.toml) against the one-phase Stefan solution
// s(t) = 2 lambda sqrt(D t), lambda exp(lambda^2) erf(lambda) = St / sqrt(pi),
// St = c (T_w - Tm) / L, with L, Tm and D from the probe (docs/applications.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <vector>

#include "mesotherm/io/case_file.hpp"
#include "mesotherm/probe.hpp"
#include "mesotherm/simulation.hpp"

namespace mesotherm {
namespace {

const std::string example = std::string(MESOTHERM_SOURCE_DIR) + "/examples/stefan-melting.toml";

/// The root of lambda exp(lambda^2) erf(lambda) = St / sqrt(pi), by bisection (the left side
/// increases from 0).
double stefan_lambda(double stefan_number) {
    const auto f = [&](double l) { return l * std::exp(l * l) * std::erf(l) - stefan_number / std::sqrt(M_PI); };
    double lo = 0.0, hi = 4.0;
    for (int it = 0; it < 200; ++it) (f(0.5 * (lo + hi)) < 0.0 ? lo : hi) = 0.5 * (lo + hi);
    return 0.5 * (lo + hi);
}

/// Rows of the initial lattice: particle indices grouped by initial y, bottom first.
std::vector<std::vector<int>> rows_of(const Matrix& positions) {
    std::map<long, std::vector<int>> rows;
    for (int i = 0; i < positions.cols(); ++i) rows[std::lround(positions(1, i) * 1000.0)].push_back(i);
    std::vector<std::vector<int>> out;
    for (auto& row : rows) out.push_back(row.second);
    return out;
}

double row_mean(const std::vector<int>& row, const std::function<double(int)>& value) {
    double sum = 0.0;
    for (int i : row) sum += value(i);
    return sum / row.size();
}

/// Where the row-mean temperature first falls below @p Tm, going up from the wall, linearly
/// interpolated between row heights; measured from the top row of the wall.
double front_position(const std::vector<std::vector<int>>& rows, int wall_rows, const Matrix& x, const Vector& T,
                      double Tm) {
    const auto y_of = [&](std::size_t k) { return row_mean(rows[k], [&](int i) { return x(1, i); }); };
    const auto T_of = [&](std::size_t k) { return row_mean(rows[k], [&](int i) { return T[i]; }); };
    for (std::size_t k = 1; k < rows.size(); ++k) {
        if (T_of(k) >= Tm) continue;
        const double f = (Tm - T_of(k - 1)) / (T_of(k) - T_of(k - 1));
        return y_of(k - 1) + f * (y_of(k) - y_of(k - 1)) - y_of(wall_rows - 1);
    }
    return NAN;
}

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

    const std::vector<std::vector<int>> rows = rows_of(system.positions());
    const int wall_rows = 2;
    Simulation simulation(system, c.model, c.integrator);
    std::vector<double> root_t, s;
    for (double t = 2.0; t <= c.run.t_end + 1e-9; t += 2.0) {
        simulation.advance_to(t);
        root_t.push_back(std::sqrt(t));
        s.push_back(front_position(rows, wall_rows, simulation.positions(), simulation.temperatures(),
                                   melting.temperature));
        ASSERT_TRUE(std::isfinite(s.back())) << "no front at t = " << t;
    }
    // Least squares s = s0 + B sqrt(t): s0 takes the discrete wall's offset (about half a row).
    const double n = s.size();
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
        sx += root_t[k], sy += s[k], sxx += root_t[k] * root_t[k], sxy += root_t[k] * s[k];
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double offset = (sy - slope * sx) / n;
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
