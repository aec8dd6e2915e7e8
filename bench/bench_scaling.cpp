// Scaling of the stiff solve with the particle count (docs/performance.md "Scaling"): the viscous
// liquid layers of bench/cases/scaling-{2d,3d}.toml at 1e3 .. 1e6 particles in 2D and 3D under
// cvode-bdf + GMRES + AMG with the default (scalar) velocity block, and with the exact block where
// it fits in memory (2D to 1e5, 3D to 1e4; 3D at 1e6 only with MESOTHERM_BENCH_3D_MILLION=1):
// `steps` internal steps timed after `warm_up` untimed
// ones (the first step starts MPI for hypre, about 0.5 s, and sets the neighbour list up).
//
// Peak memory is per process, so scripts/bench runs every size in a process of its own
// (--benchmark_filter); run together, the larger sizes report the peak of the largest so far.

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_registration.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/simulation.hpp"

namespace {

using namespace mesotherm;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Peak resident set of this process so far, in bytes.
double peak_rss_bytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return double(usage.ru_maxrss) * 1024.0;  // Linux reports kB
}

/// Current resident set, in bytes (the baseline the run's memory is counted from).
double current_rss_bytes() {
    long pages = 0, resident = 0;
    if (FILE* f = std::fopen("/proc/self/statm", "r")) {
        if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
        std::fclose(f);
    }
    return double(resident) * 4096.0;
}

struct ScalingRun {
    std::string case_file;        // under bench/cases
    std::array<int, 3> cells;     // the system.cells override
    int dimension;
    VelocityBlock block = ModelOptions{}.velocity_block;
};

std::string cells_override(const ScalingRun& run) {
    std::string text = "system.cells=[" + std::to_string(run.cells[0]) + "," + std::to_string(run.cells[1]);
    if (run.dimension == 3) text += "," + std::to_string(run.cells[2]);
    return text + "]";
}

/// Mean wall time of one full right-hand side at the initial state (each call at a new t, so
/// none is served from the model's last evaluation); about 3e5 particle-evaluations, at least 3.
double seconds_per_rhs(Model& model, const Vector& y, std::int64_t particles) {
    Vector ydot(y.size());
    const int calls = int(std::clamp<std::int64_t>(300000 / particles, 3, 300));
    model.rhs(0.0, y.data(), ydot.data(), RhsPart::Full);  // builds the list and buffers once
    const auto start = Clock::now();
    for (int k = 1; k <= calls; ++k) model.rhs(1e-9 * k, y.data(), ydot.data(), RhsPart::Full);
    return seconds_since(start) / calls;
}

/// The counters of @p after that were not yet in @p before.
IntegratorStats difference(const IntegratorStats& after, const IntegratorStats& before) {
    IntegratorStats d;
    d.steps = after.steps - before.steps;
    d.rhs_evaluations = after.rhs_evaluations - before.rhs_evaluations;
    d.preconditioner_setups = after.preconditioner_setups - before.preconditioner_setups;
    d.preconditioner_rescales = after.preconditioner_rescales - before.preconditioner_rescales;
    d.newton_iterations = after.newton_iterations - before.newton_iterations;
    d.linear_iterations = after.linear_iterations - before.linear_iterations;
    d.jacobian_products = after.jacobian_products - before.jacobian_products;
    d.jacobian_seconds = after.jacobian_seconds - before.jacobian_seconds;
    d.jacobian_product_seconds = after.jacobian_product_seconds - before.jacobian_product_seconds;
    d.preconditioner_solve_seconds = after.preconditioner_solve_seconds - before.preconditioner_solve_seconds;
    d.rhs_seconds = after.rhs_seconds - before.rhs_seconds;
    return d;
}

void scaling(benchmark::State& state, ScalingRun run, int warm_up, int steps) {
    const double baseline = current_rss_bytes();
    IntegratorStats stats;
    double elapsed = 0.0, rhs_seconds = 0.0, setup_seconds = 0.0, simulated_to = 0.0;
    std::int64_t particles = 0;
    for (auto _ : state) {
        try {
            const auto setup_start = Clock::now();
            const Case c = load_case(std::string(MESOTHERM_SOURCE_DIR) + "/bench/cases/" + run.case_file,
                                     {cells_override(run)});
            Case runnable = c;
            runnable.model.velocity_block = run.block;
            const System system = build_system(runnable);
            particles = system.size();
            {
                Model probe(system, runnable.model);
                rhs_seconds = seconds_per_rhs(probe, probe.initial_state(), particles);
            }
            Simulation sim(system, runnable.model, runnable.integrator);
            setup_seconds = seconds_since(setup_start);
            for (int k = 0; k < warm_up; ++k) sim.step();
            const IntegratorStats before = sim.stats();
            const auto start = Clock::now();
            for (int k = 0; k < steps; ++k) sim.step();
            elapsed = seconds_since(start);
            state.SetIterationTime(elapsed);
            stats = difference(sim.stats(), before);
            simulated_to = sim.time();
        } catch (const Error& error) {
            state.SkipWithError(error.what());
            return;
        }
    }
    const double n_steps = double(stats.steps), newton = double(stats.newton_iterations);
    const double per_step = elapsed / n_steps;
    state.counters["particles"] = double(particles);
    state.counters["steps"] = n_steps;
    state.counters["seconds_per_step"] = per_step;
    state.counters["newton_per_step"] = newton / n_steps;
    state.counters["krylov_per_newton"] = double(stats.linear_iterations) / newton;
    state.counters["rhs_per_step"] = double(stats.rhs_evaluations) / n_steps;
    state.counters["psetups_per_step"] = double(stats.preconditioner_setups) / n_steps;
    state.counters["rescales_per_step"] = double(stats.preconditioner_rescales) / n_steps;
    state.counters["products_per_step"] = double(stats.jacobian_products) / n_steps;
    state.counters["setup_share"] = stats.jacobian_seconds / elapsed;
    state.counters["product_share"] = stats.jacobian_product_seconds / elapsed;
    state.counters["preconditioner_solve_share"] = stats.preconditioner_solve_seconds / elapsed;
    state.counters["rhs_share"] = stats.rhs_seconds / elapsed;
    state.counters["seconds_per_rhs"] = rhs_seconds;
    state.counters["step_in_rhs_evaluations"] = per_step / rhs_seconds;
    state.counters["setup_seconds"] = setup_seconds;
    state.counters["simulated_to_t"] = simulated_to;
    state.counters["peak_rss_MB"] = peak_rss_bytes() / 1e6;
    state.counters["peak_rss_per_particle_kB"] = (peak_rss_bytes() - baseline) / 1e3 / double(particles);
}

const bool registered = [] {
    const int warm_up = 5, steps = 30;
    const std::vector<ScalingRun> runs = {
        {"scaling-2d.toml", {32, 16, 1}, 2},      // 1,024
        {"scaling-2d.toml", {100, 50, 1}, 2},     // 10,000
        {"scaling-2d.toml", {316, 158, 1}, 2},    // 99,856
        {"scaling-2d.toml", {1000, 500, 1}, 2},   // 1,000,000
        {"scaling-3d.toml", {6, 6, 7}, 3},        // 1,008
        {"scaling-3d.toml", {14, 14, 13}, 3},     // 10,192
        {"scaling-3d.toml", {29, 29, 30}, 3},     // 100,920
        {"scaling-2d.toml", {32, 16, 1}, 2, VelocityBlock::Exact},
        {"scaling-2d.toml", {100, 50, 1}, 2, VelocityBlock::Exact},
        {"scaling-2d.toml", {316, 158, 1}, 2, VelocityBlock::Exact},
        {"scaling-3d.toml", {6, 6, 7}, 3, VelocityBlock::Exact},
        {"scaling-3d.toml", {14, 14, 13}, 3, VelocityBlock::Exact},
    };
    std::vector<ScalingRun> chosen = runs;
    // 3D at 1e6 needs about 22 GB with the scalar block (21.5 kB per particle measured at 1e5), the
    // whole of a 24 GB machine: only on request.
    if (const char* million = std::getenv("MESOTHERM_BENCH_3D_MILLION"); million && std::string(million) == "1")
        chosen.push_back({"scaling-3d.toml", {63, 63, 63}, 3});  // 1,000,188
    for (const ScalingRun& run : chosen) {
        const int lattice_sites = run.dimension == 2 ? 2 : 4;
        const long n = long(lattice_sites) * run.cells[0] * run.cells[1] * (run.dimension == 3 ? run.cells[2] : 1);
        std::string name = "scaling/" + std::to_string(run.dimension) + "d/" + std::to_string(n);
        if (run.block != ModelOptions{}.velocity_block) name += "/" + to_string(run.block);
        bench::register_whole_run(name, scaling, run, warm_up, steps);
    }
    return true;
}();

}  // namespace

BENCHMARK_MAIN();
