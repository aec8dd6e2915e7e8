// Right-hand-side throughput per particle: conservative forces, dissipation (stencil + forces and
// heating), conduction and the full Model::rhs, for 2D hex (1e3 .. 1e6) and 3D fcc (1e3 .. 1e5).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench_configurations.hpp"
#include "mesotherm/model.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/physics/conduction.hpp"
#include "mesotherm/physics/conservative_potential.hpp"
#include "mesotherm/physics/dissipation.hpp"
#include "mesotherm/physics/velocity_gradient.hpp"

namespace mesotherm::bench {
namespace {

// Everything the terms need, built once per benchmark (the neighbour list is not timed).
struct Fixture {
    System system;
    ModelOptions options = benchmark_model();
    ConservativePotential potential{options.potential, system.dim()};
    NeighborList neighbors{2.0 * options.potential.r0, options.skin * options.potential.r0};

    Fixture(int dim, double particles) : system(benchmark_crystal(dim, particles)) {
        neighbors.build(system.box(), system.positions());
    }
};

void report(benchmark::State& state, int particles) {
    state.SetItemsProcessed(state.iterations() * particles);
    state.counters["particles"] = particles;
    // Wall seconds per particle-evaluation (shown with an SI prefix, e.g. 250n = 250 ns).
    state.counters["s_per_particle"] =
        benchmark::Counter(particles, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void conservative(benchmark::State& state, int dim, double particles) {
    Fixture f(dim, particles);
    PotentialEvaluation out;
    f.potential.evaluate(f.system.box(), f.neighbors, f.system.positions(), f.system.temperatures(), out);  // warm-up
    for (auto _ : state) {
        f.potential.evaluate(f.system.box(), f.neighbors, f.system.positions(), f.system.temperatures(), out);
        benchmark::DoNotOptimize(out.energy);
    }
    report(state, f.system.size());
}

void dissipation(benchmark::State& state, int dim, double particles) {
    Fixture f(dim, particles);
    const PotentialEvaluation potential =
        f.potential.evaluate(f.system.box(), f.neighbors, f.system.positions(), f.system.temperatures());
    const Vector weights = dissipation_weights(f.options.dissipation.weight, potential.particle_energy, 1.0);
    const auto once = [&] {
        const GradientStencil stencil = build_gradient_stencil(f.system.box(), f.system.positions(), f.neighbors,
                                                               f.options.dissipation, f.options.potential.r0);
        const DissipationEvaluation d =
            evaluate_dissipation(f.options.dissipation, f.options.heat.heating, stencil, f.system.velocities(), weights);
        benchmark::DoNotOptimize(d.total);
    };
    once();  // warm-up
    for (auto _ : state) once();
    report(state, f.system.size());
}

void heat(benchmark::State& state, int dim, double particles) {
    Fixture f(dim, particles);
    const auto once = [&] {
        const ConductionResult q = conduct(f.options.heat, f.options.potential.r0, f.system.box(),
                                           f.system.positions(), f.system.temperatures(), f.neighbors);
        benchmark::DoNotOptimize(q.heat.data());
    };
    once();  // warm-up
    for (auto _ : state) once();
    report(state, f.system.size());
}

void full_rhs(benchmark::State& state, int dim, double particles) {
    const System system = benchmark_crystal(dim, particles);
    Model model(system, benchmark_model());
    const Vector y = model.initial_state();
    Vector ydot(y.size());
    model.rhs(0.0, y.data(), ydot.data(), RhsPart::Full);  // warm-up: the first call may size workspaces
    for (auto _ : state) {
        model.rhs(0.0, y.data(), ydot.data(), RhsPart::Full);
        benchmark::DoNotOptimize(ydot.data());
    }
    report(state, system.size());
}

// Fixed iteration counts (2e5 particle-evaluations, at least one), so each fixture is built once; every
// benchmark makes one untimed warm-up call first, so one iteration at 1e6 is a steady-state call.
std::int64_t iterations_for(double particles) { return std::max<std::int64_t>(1, std::int64_t(2e5 / particles)); }

void register_all() {
    using Term = void (*)(benchmark::State&, int, double);
    const std::vector<std::pair<std::string, Term>> terms = {
        {"conservative", conservative}, {"dissipation", dissipation}, {"heat", heat}, {"full_rhs", full_rhs}};
    for (const auto& [name, term] : terms)
        for (int dim : {2, 3})
            for (double n : dim == 2 ? std::vector<double>{1e3, 1e4, 1e5, 1e6} : std::vector<double>{1e3, 1e4, 1e5}) {
                const std::string label = name + "/" + std::to_string(dim) + "d/" + std::to_string(int(n));
                benchmark::RegisterBenchmark(label.c_str(), term, dim, n)
                    ->Iterations(iterations_for(n))
                    ->UseRealTime()  // wall time: comparable with LAMMPS' timers and across thread counts
                    ->Unit(benchmark::kMillisecond);
            }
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
