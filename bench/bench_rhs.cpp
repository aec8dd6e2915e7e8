// Right-hand-side throughput per particle: conservative forces, dissipation (stencil + forces and
// heating), conduction (each with the shared pair geometry it needs) and the full Model::rhs, for 2D hex (1e3 .. 1e6) and 3D fcc (1e3 .. 1e5).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bench_configurations.hpp"
#include "mesotherm/model.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/pair_geometry.hpp"
#include "mesotherm/physics/conduction.hpp"
#include "mesotherm/physics/conservative_potential.hpp"
#include "mesotherm/physics/dissipation.hpp"
#include "mesotherm/physics/velocity_gradient.hpp"

namespace mesotherm::bench {
namespace {

// Everything the terms need, built once per benchmark (the neighbour list is not timed; the pair
// geometry is, since every evaluation computes it: each term's figure includes it).
struct Fixture {
    System system;
    ModelOptions options = benchmark_model();
    ConservativePotential potential{options.potential, system.dim()};
    NeighborList neighbors{2.0 * options.potential.r0, options.skin * options.potential.r0};
    PairGeometryBuffer geometry;
    ConservativeWorkspace work;
    Matrix forces;
    Vector gradient;

    Fixture(int dim, double particles) : system(benchmark_crystal(dim, particles)) {
        neighbors.build(system.box(), system.positions());
        forces = Matrix::Zero(dim, system.size());
        gradient = Vector::Zero(system.size());
    }
    /// The shared pair geometry and the conservative potential: what an evaluation always pays.
    void evaluate_potential(double range) {
        geometry.build(system.box(), neighbors, system.positions(), range);
        forces.setZero();
        gradient.setZero();
        potential.evaluate(geometry.view(), system.temperatures().data(), work, forces.data(), gradient.data());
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
    const double range = f.potential.cutoff();
    f.evaluate_potential(range);  // warm-up
    for (auto _ : state) {
        f.evaluate_potential(range);
        benchmark::DoNotOptimize(f.forces.data());
    }
    report(state, f.system.size());
}

void dissipation(benchmark::State& state, int dim, double particles) {
    Fixture f(dim, particles);
    const double support = f.options.dissipation.radius * f.options.potential.r0;
    f.evaluate_potential(std::max(support, f.potential.cutoff()));
    Vector weights(f.system.size());
    for (int i = 0; i < f.system.size(); ++i) weights[i] = std::abs(f.work.particle_energy[i]);
    GradientStencil stencil;
    DissipationEvaluation d;
    const auto once = [&] {
        f.geometry.build(f.system.box(), f.neighbors, f.system.positions(), support);
        fill_gradient_stencil(f.geometry.view(), f.options.dissipation, f.options.potential.r0, stencil);
        evaluate_dissipation(f.options.dissipation, f.options.heat.heating, stencil, f.system.velocities(), weights, d);
        benchmark::DoNotOptimize(d.total);
    };
    once();  // warm-up
    for (auto _ : state) once();
    report(state, f.system.size());
}

void heat(benchmark::State& state, int dim, double particles) {
    Fixture f(dim, particles);
    const double support = f.options.heat.radius * f.options.potential.r0;
    Vector q = Vector::Zero(f.system.size());
    const auto once = [&] {
        f.geometry.build(f.system.box(), f.neighbors, f.system.positions(), support);
        q.setZero();
        add_conduction(f.options.heat, f.options.potential.r0, f.geometry.view(), f.system.temperatures().data(),
                       q.data());
        benchmark::DoNotOptimize(q.data());
    };
    once();  // warm-up
    for (auto _ : state) once();
    report(state, f.system.size());
}

void full_rhs(benchmark::State& state, int dim, double particles) {
    const System system = benchmark_crystal(dim, particles);
    Model model(system, benchmark_model());
    // Two nearby states, alternated: the model serves a repeated point from its last evaluation.
    const Vector y = model.initial_state();
    Vector nearby = y;
    nearby[0] += 1e-9;
    const Vector* states[2] = {&y, &nearby};
    Vector ydot(y.size());
    model.rhs(0.0, y.data(), ydot.data(), RhsPart::Full);  // warm-up: the first call may size workspaces
    int which = 0;
    for (auto _ : state) {
        which ^= 1;
        model.rhs(0.0, states[which]->data(), ydot.data(), RhsPart::Full);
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
