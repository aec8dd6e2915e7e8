// Owner-computes loops give the same bits for any thread count: whole trajectories with 1, 2 and
// 3 OpenMP threads are identical on every path of a run, in 2D and in 3D: the implicit runs
// with KLU, with GMRES and the sparse-LU block preconditioner, with GMRES and the AMG block
// preconditioner, and velocity Verlet (explicit) with either scheme. The crystals are just large enough that the
// per-particle loops really run on a team (threading.hpp: min_particles_for_threads).

#include <gtest/gtest.h>

#include <omp.h>

#include <cstring>
#include <string>
#include <vector>

#include "mesotherm/simulation.hpp"
#include "support/configurations.hpp"
#include "linear/open_mpi_leak_hooks.hpp"  // the AMG block solver starts MPI
#include "core/threading.hpp"

namespace mesotherm {
namespace {

// 2D: a 64 x 8 hex strip (1024 particles); 3D: a 64 x 2 x 2 fcc rod (1024), free surfaces. Long
// and thin, so that KLU's fill-in stays small (an 8 x 4 x 8 fcc block took over 30 s per KLU run,
// the rod 4 s). The bottom layer (y below its lowest particle + 1) is a hot floor with held
// velocities.
System hot_floor_crystal(int dim) {
    LatticeSpec spec = testing::small_spec(dim, 6, false);
    spec.cells = dim == 2 ? std::array<int, 3>{64, 8, 1} : std::array<int, 3>{64, 2, 2};
    System s = testing::disordered_crystal(spec, 0.05, 21, 0.1, 0.3, 0.1);
    Region floor;
    floor.hi[1] = s.box().lo[1] + 1.0;
    s.add_group("floor", floor);
    return s;
}

// In 3D every radius is 1.4 (the first neighbour shell), for the same reason.
ModelOptions viscous_conducting(int dim) {
    ModelOptions o;
    if (dim == 3) o.potential.pair_cutoff = o.potential.kernel_radius = o.dissipation.radius = o.heat.radius = 1.4;
    o.potential.pair = PairForm::Ostermeyer;
    o.potential.mixing = MixingMode::Linear;
    o.dissipation_enabled = true;
    o.dissipation.eta = 20.0;
    o.dissipation.zeta = 10.0;
    o.heat.conductivity = 0.5;
    GroupCondition hot;
    hot.group = "floor";
    hot.hold_velocity = true;
    hot.hold_temperature = true;
    hot.temperature = 0.8;
    o.conditions = {hot};
    return o;
}

enum class Path { Klu, GmresLu, GmresAmg, Verlet, VerletOneEvaluation };

struct ThreadCase {
    int dim;
    Path path;
};

std::string name_of(const ThreadCase& c) {
    const char* path = c.path == Path::Klu       ? "Klu"
                       : c.path == Path::GmresLu ? "GmresLuBlocks"
                       : c.path == Path::GmresAmg ? "GmresAmgBlocks"
                       : c.path == Path::Verlet   ? "Verlet"
                                                  : "VerletOneEvaluation";
    return std::string(path) + std::to_string(c.dim) + "D";
}

struct Run {
    ModelOptions model;
    IntegratorOptions integrator;
    double end_time = 0.0;
};

Run run_of(const ThreadCase& c) {
    Run run;
    run.model = viscous_conducting(c.dim);
    if (c.path == Path::Verlet || c.path == Path::VerletOneEvaluation) {
        run.model.dissipation.eta = run.model.dissipation.zeta = 0.1;  // Verlet's step stays stable at dt = 0.005
        run.integrator.method = Method::Verlet;
        run.integrator.dt = 0.005;
        if (c.path == Path::VerletOneEvaluation) {
            run.integrator.verlet_scheme = VerletScheme::GrootWarren;
            run.integrator.verlet_lambda = 0.65;
        }
        run.end_time = 0.5;  // 100 steps
        return run;
    }
    run.integrator.method = Method::CvodeBdf;
    run.integrator.rtol = 1e-6;
    run.end_time = 0.02;  // about 40 (2D) or 70 (3D) steps
    switch (c.path) {
        case Path::Klu: run.integrator.linear_solver = LinearSolver::Klu; break;
        case Path::GmresLu:
            run.integrator.linear_solver = LinearSolver::Gmres;
            run.model.block_solver = BlockSolver::SparseLu;
            break;
        default:
            run.integrator.linear_solver = LinearSolver::Gmres;
            run.model.block_solver = BlockSolver::Amg;
            break;
    }
    return run;
}

struct Trajectory {
    std::vector<double> state;
    IntegratorStats stats;
};

Trajectory final_state(int threads, const ThreadCase& c) {
    const Run run = run_of(c);
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    Simulation sim(hot_floor_crystal(c.dim), run.model, run.integrator);
    EXPECT_GE(sim.layout().particles, min_particles_for_threads) << "too small to be threaded";
    sim.advance_to(run.end_time);
    omp_set_num_threads(before);
    const double* y = sim.state();
    return {std::vector<double>(y, y + sim.layout().size()), sim.stats()};
}

class Threads : public ::testing::TestWithParam<ThreadCase> {};

TEST_P(Threads, OneTwoAndThreeThreadsGiveTheSameBits) {
    const Trajectory one = final_state(1, GetParam());
    EXPECT_GT(one.stats.steps, 1) << "a trajectory, not a single step";
    for (int threads : {2, 3}) {  // 3: an uneven split
        const Trajectory many = final_state(threads, GetParam());
        ASSERT_EQ(many.state.size(), one.state.size());
        EXPECT_EQ(many.stats.steps, one.stats.steps) << threads << " threads";
        EXPECT_EQ(std::memcmp(many.state.data(), one.state.data(), sizeof(double) * one.state.size()), 0)
            << threads << " threads changed the trajectory";
    }
}

std::vector<ThreadCase> every_path_in_2d_and_3d() {
    std::vector<ThreadCase> cases;
    for (int dim : {2, 3})
        for (Path path : {Path::Klu, Path::GmresLu, Path::GmresAmg, Path::Verlet, Path::VerletOneEvaluation}) cases.push_back({dim, path});
    return cases;
}

INSTANTIATE_TEST_SUITE_P(EveryPath, Threads, ::testing::ValuesIn(every_path_in_2d_and_3d()),
                         [](const auto& info) { return name_of(info.param); });

}  // namespace
}  // namespace mesotherm
