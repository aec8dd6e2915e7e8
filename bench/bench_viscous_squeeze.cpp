// Time to solution of examples/viscous-squeeze.toml (the stiff viscous example) at rtol 1e-6
// with every method, against a cvode-bdf reference at rtol 1e-10. Explicit methods would need
// millions of steps: they run over a fraction of the interval (every step costs the same) and
// time_to_solution_s extrapolates to the case's t_end.

#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <string>

#include "bench_registration.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/simulation.hpp"

namespace {

using namespace mesotherm;

const Case& squeeze_case() {
    static const Case c = load_case(std::string(MESOTHERM_SOURCE_DIR) + "/examples/viscous-squeeze.toml");
    return c;
}

/// Largest |eigenvalue| of the velocity-velocity Jacobian block at the initial state.
double stiffest_rate(const System& system) {
    Model model(system, squeeze_case().model);
    const Vector y = model.initial_state();
    CsrMatrix jac;
    model.jacobian(0.0, y.data(), RhsPart::Full, jac);
    const StateLayout L = model.layout();
    const auto n = L.block_size(Block::Velocity), off = L.offset(Block::Velocity);
    Eigen::MatrixXd vv = Eigen::MatrixXd::Zero(n, n);
    for (std::int64_t r = 0; r < n; ++r)
        for (std::int64_t k = jac.row_start[off + r]; k < jac.row_start[off + r + 1]; ++k) {
            const std::int64_t c = jac.col_index[k] - off;
            if (c >= 0 && c < n) vv(r, c) = jac.values[k];
        }
    return vv.eigenvalues().cwiseAbs().maxCoeff();
}

double rms(const Matrix& a, const Matrix& b) { return std::sqrt((a - b).squaredNorm() / double(a.size())); }

void squeeze(benchmark::State& state, Method method, double fraction) {
    const Case& c = squeeze_case();
    const System system = build_system(c);
    const double t_end = fraction * c.run.t_end;
    IntegratorOptions reference_options = c.integrator;
    reference_options.method = Method::CvodeBdf;
    reference_options.rtol = 1e-10;
    reference_options.atol_position = reference_options.atol_velocity = reference_options.atol_temperature = 1e-12;
    reference_options.max_steps = 10000000;
    Simulation reference(system, c.model, reference_options);
    reference.advance_to(t_end);

    IntegratorOptions options = c.integrator;
    options.method = method;
    options.linear_solver = LinearSolver::Automatic;
    options.rtol = 1e-6;
    options.max_steps = 100000000;
    if (method == Method::Verlet) options.dt = 0.5 * 2.0 / stiffest_rate(system);  // half the stability limit
    IntegratorStats stats;
    double elapsed = 0.0, position_error = 0.0;
    for (auto _ : state) {
        try {
            Simulation sim(system, c.model, options);
            const auto start = std::chrono::steady_clock::now();
            sim.advance_to(t_end);
            elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            state.SetIterationTime(elapsed);
            stats = sim.stats();
            position_error = rms(sim.positions(), reference.positions());
        } catch (const Error& error) {
            state.SkipWithError(error.what());
            break;
        }
    }
    state.counters["simulated_to_t"] = t_end;
    state.counters["time_to_solution_s"] = elapsed / fraction;
    state.counters["steps"] = double(stats.steps);
    state.counters["rms_x_error"] = position_error;
    if (method == Method::Verlet) state.counters["dt"] = options.dt;
}

const bool registered = [] {
    const struct {
        Method method;
        double fraction;
    } runs[] = {{Method::CvodeBdf, 1.0},   {Method::ArkodeImex, 1.0}, {Method::ArkodeDirk, 1.0},
                {Method::CvodeAdams, 0.01}, {Method::ArkodeErk, 0.01}, {Method::Verlet, 0.01}};
    for (const auto& run : runs) {
        bench::register_whole_run("viscous_squeeze/" + to_string(run.method), squeeze, run.method, run.fraction);
    }
    return true;
}();

}  // namespace

BENCHMARK_MAIN();
