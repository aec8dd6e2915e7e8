// Strong scaling over MPI processes (issue 11, docs/scaling.md): the stiff viscous layer of
// bench/cases/scaling-2d.toml at 1e5 and 1e6 particles under cvode-bdf + GMRES + AMG, run as
//
//   mpirun -np P bench/bench_mpi_scaling --benchmark_filter=...
//
// for P = 1 (serial: no communicator) and P = 2. `steps` internal steps are timed after
// `warm_up` untimed ones; every process runs the one iteration in step, rank 0 reports. Peak
// memory is per process (scripts/bench --mpi-scaling runs every size in processes of its own).

#include <benchmark/benchmark.h>
#include <mpi.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench_registration.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/h5md_writer.hpp"
#include "mesotherm/parallel/communicator.hpp"
#include "mesotherm/parallel/distributed_model.hpp"
#include "mesotherm/simulation.hpp"

namespace {

using namespace mesotherm;

double peak_rss_bytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return double(usage.ru_maxrss) * 1024.0;
}

double max_over_ranks(double value) {
    MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return value;
}

double sum_over_ranks(double value) {
    MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return value;
}

/// Mean wall time of one full right-hand side at the initial state, over every process.
double seconds_per_rhs(OdeProblem& problem, const double* y, std::int64_t particles) {
    Vector ydot(problem.size());
    const int calls = int(std::max<std::int64_t>(3, std::min<std::int64_t>(300, 300000 / particles)));
    problem.rhs(0.0, y, ydot.data(), RhsPart::Full);
    MPI_Barrier(MPI_COMM_WORLD);
    const double start = MPI_Wtime();
    for (int k = 1; k <= calls; ++k) problem.rhs(1e-9 * k, y, ydot.data(), RhsPart::Full);
    return max_over_ranks(MPI_Wtime() - start) / calls;
}

void strong_scaling(benchmark::State& state, std::array<int, 2> cells, int warm_up, int steps) {
    int processes = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &processes);
    const Communicator world(MPI_COMM_WORLD);
    IntegratorStats before, after;
    double elapsed = 0.0, rhs_seconds = 0.0, setup_seconds = 0.0;
    double ghosts_max = 0.0, ghosts_total = 0.0, values_sent_max = 0.0, exchanges_per_step = 0.0;
    double gather_seconds = 0.0, write_seconds = 0.0;
    std::int64_t particles = 0;
    for (auto _ : state) {
        try {
            MPI_Barrier(MPI_COMM_WORLD);
            const double setup_start = MPI_Wtime();
            const std::string cells_text =
                "system.cells=[" + std::to_string(cells[0]) + "," + std::to_string(cells[1]) + "]";
            const Case c = load_case(std::string(MESOTHERM_SOURCE_DIR) + "/bench/cases/scaling-2d.toml", {cells_text});
            const System system = build_system(c);
            particles = system.size();
            Simulation sim(system, c.model, c.integrator, 0.0, processes > 1 ? &world : nullptr);
            setup_seconds = max_over_ranks(MPI_Wtime() - setup_start);
            {
                const Vector y = Eigen::Map<const Vector>(sim.state(), sim.layout().size());
                rhs_seconds = seconds_per_rhs(sim.problem(), y.data(), particles);
            }
            for (int k = 0; k < warm_up; ++k) sim.step();
            auto* distributed = dynamic_cast<DistributedModel*>(&sim.problem());
            const double exchanges_before = distributed ? double(distributed->halo_exchanges()) : 0.0;
            before = sim.stats();
            MPI_Barrier(MPI_COMM_WORLD);
            const double start = MPI_Wtime();
            for (int k = 0; k < steps; ++k) sim.step();
            elapsed = max_over_ranks(MPI_Wtime() - start);
            after = sim.stats();
            state.SetIterationTime(elapsed);
            // Output goes through rank 0: gather the whole state there, then write one frame.
            MPI_Barrier(MPI_COMM_WORLD);
            const double gather_start = MPI_Wtime();
            const Vector whole = sim.gathered_state();
            gather_seconds = max_over_ranks(MPI_Wtime() - gather_start);
            if (sim.is_root()) {
                const double write_start = MPI_Wtime();
                H5mdWriter writer("/tmp/bench_mpi_scaling_frame.h5", system.box(), system.masses());
                const StateLayout whole_layout{system.dim(), system.size()};
                writer.append_frame(0, sim.time(), whole_layout.positions(whole.data()),
                                    whole_layout.velocities(whole.data()), whole_layout.temperatures(whole.data()));
                writer.close();
                write_seconds = MPI_Wtime() - write_start;
                std::remove("/tmp/bench_mpi_scaling_frame.h5");
                std::remove("/tmp/bench_mpi_scaling_frame.xmf");
            }
            if (distributed) {
                ghosts_max = max_over_ranks(distributed->ghosts());
                ghosts_total = sum_over_ranks(distributed->ghosts());
                values_sent_max = max_over_ranks(double(distributed->halo_values_sent()));
                exchanges_per_step = (double(distributed->halo_exchanges()) - exchanges_before) / steps;
            }
        } catch (const Error& error) {
            state.SkipWithError(error.what());
            return;
        }
    }
    const double n_steps = double(after.steps - before.steps);
    const double newton = double(after.newton_iterations - before.newton_iterations);
    state.counters["processes"] = processes;
    state.counters["particles"] = double(particles);
    state.counters["steps"] = n_steps;
    state.counters["seconds_per_step"] = elapsed / n_steps;
    state.counters["seconds_per_rhs"] = rhs_seconds;
    state.counters["newton_per_step"] = newton / n_steps;
    state.counters["krylov_per_newton"] = double(after.linear_iterations - before.linear_iterations) / newton;
    state.counters["rhs_per_step"] = double(after.rhs_evaluations - before.rhs_evaluations) / n_steps;
    state.counters["setup_seconds"] = setup_seconds;
    state.counters["ghosts_per_process_max"] = ghosts_max;
    state.counters["ghosts_total"] = ghosts_total;
    state.counters["halo_MB_sent_per_exchange_max"] = values_sent_max * 8.0 / 1e6;
    state.counters["halo_exchanges_per_step"] = exchanges_per_step;
    state.counters["gather_seconds"] = gather_seconds;
    state.counters["frame_write_seconds"] = max_over_ranks(write_seconds);
    state.counters["peak_rss_MB_per_process_max"] = max_over_ranks(peak_rss_bytes()) / 1e6;
    state.counters["peak_rss_MB_total"] = sum_over_ranks(peak_rss_bytes()) / 1e6;
}

const bool registered = [] {
    const int warm_up = 3, steps = 10;
    for (const std::array<int, 2> cells : {std::array<int, 2>{316, 158}, std::array<int, 2>{1000, 500}}) {
        const long n = 2L * cells[0] * cells[1];
        bench::register_whole_run("mpi_scaling/2d/" + std::to_string(n), strong_scaling, cells, warm_up, steps);
    }
    return true;
}();

/// Prints nothing: the reports of the processes other than rank 0.
class SilentReporter : public benchmark::BenchmarkReporter {
public:
    bool ReportContext(const Context&) override { return true; }
    void ReportRuns(const std::vector<Run>&) override {}
};

}  // namespace

int main(int argc, char** argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    // Only rank 0 writes --benchmark_out; every process runs the same benchmarks.
    std::vector<char*> arguments;
    for (int k = 0; k < argc; ++k)
        if (rank == 0 || std::strncmp(argv[k], "--benchmark_out", 15) != 0) arguments.push_back(argv[k]);
    int count = static_cast<int>(arguments.size());
    benchmark::Initialize(&count, arguments.data());
    if (rank == 0) {
        benchmark::RunSpecifiedBenchmarks();
    } else {
        SilentReporter silent;
        benchmark::RunSpecifiedBenchmarks(&silent);
    }
    benchmark::Shutdown();
    MPI_Finalize();
    return 0;
}
