// Implicit machinery against N: Model::jacobian assembly (time, nonzeros, bytes per particle),
// cvode-bdf steps with KLU and with preconditioned GMRES, and time to solution of the stiff
// viscous case (tests/test_simulation.cpp, StiffViscousCase) with every method at rtol 1e-6.
#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "bench_configurations.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/simulation.hpp"

namespace mesotherm::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

void jacobian_assembly(benchmark::State& state, double particles) {
    const System system = benchmark_crystal(2, particles);
    Model model(system, benchmark_model());
    const Vector y = model.initial_state();
    CsrMatrix jac;
    const auto start = Clock::now();
    model.jacobian(0.0, y.data(), RhsPart::Full, jac);  // first call also builds the two-hop pattern
    const double first_call = seconds_since(start);
    Vector perturbed = y;
    for (auto _ : state) {
        perturbed[perturbed.size() - 1] += 1e-9;  // a new point: defeats the model's Jacobian cache
        model.jacobian(0.0, perturbed.data(), RhsPart::Full, jac);
        benchmark::DoNotOptimize(jac.values.data());
    }
    const double n = system.size();
    const double bytes = 8.0 * (double(jac.col_index.size()) + double(jac.values.size()) + double(jac.row_start.size()));
    state.counters["particles"] = n;
    state.counters["nonzeros_per_particle"] = double(jac.nonzeros()) / n;
    state.counters["bytes_per_particle"] = bytes / n;
    state.counters["first_call_s"] = first_call;
    state.counters["s_per_particle"] =
        benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

IntegratorOptions bdf_options(LinearSolver solver) {
    IntegratorOptions o;
    o.method = Method::CvodeBdf;
    o.linear_solver = solver;
    o.rtol = 1e-6;
    o.atol_position = o.atol_velocity = o.atol_temperature = 1e-8;
    return o;
}

// A few internal steps from a fresh integrator (construction not timed): cost per step.
void bdf_steps(benchmark::State& state, LinearSolver solver, double particles, int steps) {
    const System system = benchmark_crystal(2, particles);
    IntegratorStats stats;
    for (auto _ : state) {
        Simulation sim(system, benchmark_model(), bdf_options(solver));
        const auto start = Clock::now();
        for (int k = 0; k < steps; ++k) sim.step();
        state.SetIterationTime(seconds_since(start));
        stats = sim.stats();
    }
    const double n = system.size();
    state.counters["particles"] = n;
    state.counters["s_per_step"] = benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate |
                                                                 benchmark::Counter::kInvert);
    state.counters["s_per_step_particle"] = benchmark::Counter(
        steps * n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    state.counters["rhs_evals"] = double(stats.rhs_evaluations);
    state.counters["jac_setups"] = double(stats.jacobian_setups);
    state.counters["newton_iters"] = double(stats.newton_iterations);
    state.counters["linear_iters"] = double(stats.linear_iterations);
    state.counters["rhs_s"] = stats.rhs_seconds;
    state.counters["jacobian_s"] = stats.jacobian_seconds;
    state.counters["linear_s"] = stats.linear_solve_seconds;
}

// ---- The stiff viscous case: 30 particles, eta = zeta = 4e5, to t = 2.

System stiff_crystal() {
    LatticeSpec spec;
    spec.kind = LatticeKind::Hex;
    spec.cells = {5, 3, 1};
    System system = System::from_lattice(spec);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int i = 0; i < system.size(); ++i)
        for (int c = 0; c < 2; ++c) system.positions()(c, i) += 0.05 * unit(rng);
    system.set_uniform_temperature(0.2);
    return system;
}

ModelOptions stiff_model() {
    ModelOptions o;
    o.potential.pair_cutoff = 1.8;
    o.potential.kernel_radius = 1.8;
    o.potential.alpha = 0.5;
    o.dissipation_enabled = true;
    o.dissipation.eta = o.dissipation.zeta = 4.0e5;
    o.dissipation.radius = 1.8;
    o.heat.conductivity = 0.5;
    o.heat.radius = 1.6;
    return o;
}

constexpr double kStiffEnd = 2.0;

// Largest |eigenvalue| of the velocity block of the Jacobian: verlet is stable for dt < 2 / rate.
double stiffest_rate() {
    Model model(stiff_crystal(), stiff_model());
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

IntegratorOptions stiff_options(Method method, LinearSolver solver, double rtol) {
    IntegratorOptions o;
    o.method = method;
    o.linear_solver = solver;
    o.rtol = rtol;
    o.atol_position = o.atol_velocity = o.atol_temperature = rtol * 1e-2;
    o.max_steps = 10000000;
    if (method == Method::Verlet) o.dt = 0.5 * 2.0 / stiffest_rate();  // half the stability limit
    return o;
}

double rms(const Matrix& a, const Matrix& b) { return std::sqrt((a - b).squaredNorm() / double(a.size())); }

// Explicit methods need millions of steps here: they run over @p fraction of the interval (every
// step costs the same), and time_to_solution_s extrapolates to t = 2.
void stiff_case(benchmark::State& state, Method method, LinearSolver solver, double fraction) {
    const double t_end = fraction * kStiffEnd;
    Simulation reference(stiff_crystal(), stiff_model(), stiff_options(Method::CvodeBdf, LinearSolver::Automatic, 1e-10));
    reference.advance_to(t_end);
    const IntegratorOptions options = stiff_options(method, solver, 1e-6);
    IntegratorStats stats;
    double position_error = 0.0, temperature_error = 0.0, elapsed = 0.0;
    for (auto _ : state) {
        try {
            Simulation sim(stiff_crystal(), stiff_model(), options);
            const auto start = Clock::now();
            sim.advance_to(t_end);
            elapsed = seconds_since(start);
            state.SetIterationTime(elapsed);
            stats = sim.stats();
            position_error = rms(sim.positions(), reference.positions());
            temperature_error = rms(sim.temperatures(), reference.temperatures());
        } catch (const Error& error) {
            state.SkipWithError(error.what());
            break;
        }
    }
    state.counters["simulated_to_t"] = t_end;
    state.counters["time_to_solution_s"] = elapsed / fraction;
    state.counters["steps"] = double(stats.steps);
    state.counters["rhs_evals"] = double(stats.rhs_evaluations);
    state.counters["jac_setups"] = double(stats.jacobian_setups);
    state.counters["rms_x_error"] = position_error;
    state.counters["rms_T_error"] = temperature_error;
    if (method == Method::Verlet) state.counters["dt"] = options.dt;
}

void register_all() {
    for (double n : {1e3, 3e3, 1e4, 3e4})
        benchmark::RegisterBenchmark(("jacobian/2d/" + std::to_string(int(n))).c_str(), jacobian_assembly, n)
            ->Iterations(n > 1.5e4 ? 1 : 3)
            ->Unit(benchmark::kMillisecond);
    // From 1e2 up: the sizes around the crossover that LinearSolver::Automatic uses.
    for (double n : {1e2, 3e2, 1e3, 3e3})
        benchmark::RegisterBenchmark(("cvode_bdf_klu_5_steps/2d/" + std::to_string(int(n))).c_str(), bdf_steps,
                                     LinearSolver::Klu, n, 5)
            ->Iterations(1)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
    // 1e4 takes 95 s (preconditioner LU), so the default run stops at 3e3.
    for (double n : {1e2, 3e2, 1e3, 3e3})
        benchmark::RegisterBenchmark(("cvode_bdf_gmres_5_steps/2d/" + std::to_string(int(n))).c_str(), bdf_steps,
                                     LinearSolver::Gmres, n, 5)
            ->Iterations(1)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
    const std::vector<std::tuple<std::string, Method, LinearSolver, double>> methods = {
        {"cvode-bdf:klu", Method::CvodeBdf, LinearSolver::Klu, 1.0},
        {"cvode-bdf:dense", Method::CvodeBdf, LinearSolver::Dense, 1.0},
        {"cvode-bdf:gmres", Method::CvodeBdf, LinearSolver::Gmres, 1.0},
        {"arkode-imex:klu", Method::ArkodeImex, LinearSolver::Klu, 1.0},
        {"arkode-dirk:klu", Method::ArkodeDirk, LinearSolver::Klu, 1.0},
        {"arkode-erk", Method::ArkodeErk, LinearSolver::Automatic, 0.0025},
        {"verlet", Method::Verlet, LinearSolver::Automatic, 0.0025}};
    for (const auto& [name, method, solver, fraction] : methods)
        benchmark::RegisterBenchmark(("stiff_viscous_to_t2/" + name).c_str(), stiff_case, method, solver, fraction)
            ->Iterations(1)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
}

}  // namespace
}  // namespace mesotherm::bench

int main(int argc, char** argv) {
    mesotherm::bench::register_all();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
