// Owner-computes loops give the same bits for any thread count: whole trajectories with 1, 2 and
// 3 OpenMP threads are identical, for an implicit viscous, conducting run and for Verlet. The slab
// is just large enough that the per-particle loops really run on a team (threading.hpp).

#include <gtest/gtest.h>

#include <omp.h>

#include <cstring>
#include <initializer_list>
#include <vector>

#include "mesotherm/simulation.hpp"
#include "support/configurations.hpp"
#include "linear/open_mpi_leak_hooks.hpp"  // 1088 particles on GMRES: the AMG blocks
#include "threading.hpp"

namespace mesotherm {
namespace {

System hot_floor_slab() {
    LatticeSpec spec = testing::small_spec(2, 6, false);
    spec.cells = {32, 17, 1};
    System s = testing::disordered_crystal(spec, 0.05, 21, 0.1, 0.3, 0.1);
    Region floor;
    floor.hi[1] = s.box().lo[1] + 1.0;
    s.add_group("floor", floor);
    return s;
}

ModelOptions viscous_conducting() {
    ModelOptions o;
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

std::vector<double> final_state(int threads, const ModelOptions& model, const IntegratorOptions& integrator,
                                double end_time) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    Simulation sim(hot_floor_slab(), model, integrator);
    EXPECT_GE(sim.layout().particles, min_particles_for_threads) << "too small to be threaded";
    sim.advance_to(end_time);
    omp_set_num_threads(before);
    const double* y = sim.state();
    return std::vector<double>(y, y + sim.layout().size());
}

// Compares 1 thread with each of @p counts.
void expect_identical_for_thread_counts(std::initializer_list<int> counts, const ModelOptions& model,
                                        const IntegratorOptions& integrator, double end_time) {
    const std::vector<double> one = final_state(1, model, integrator, end_time);
    for (int threads : counts) {
        const std::vector<double> many = final_state(threads, model, integrator, end_time);
        ASSERT_EQ(many.size(), one.size());
        EXPECT_EQ(std::memcmp(many.data(), one.data(), sizeof(double) * one.size()), 0)
            << threads << " threads changed the trajectory";
    }
}

TEST(Threads, ImplicitViscousConductingRunIsBitwiseTheSameForAnyThreadCount) {
    IntegratorOptions o;
    o.method = Method::CvodeBdf;
    o.rtol = 1e-6;
    expect_identical_for_thread_counts({3}, viscous_conducting(), o, 0.02);  // 3: an uneven split
}

TEST(Threads, GmresRunIsBitwiseTheSameForAnyThreadCount) {
    IntegratorOptions o;
    o.method = Method::CvodeBdf;
    o.linear_solver = LinearSolver::Gmres;
    o.rtol = 1e-6;
    expect_identical_for_thread_counts({3}, viscous_conducting(), o, 0.02);  // 3: an uneven split
}

TEST(Threads, VerletRunIsBitwiseTheSameForAnyThreadCount) {
    ModelOptions model = viscous_conducting();
    model.dissipation.eta = model.dissipation.zeta = 0.1;
    IntegratorOptions o;
    o.method = Method::Verlet;
    o.dt = 0.005;
    expect_identical_for_thread_counts({2, 3}, model, o, 0.5);
}

TEST(Threads, OneEvaluationVerletRunIsBitwiseTheSameForAnyThreadCount) {
    ModelOptions model = viscous_conducting();
    model.dissipation.eta = model.dissipation.zeta = 0.1;
    IntegratorOptions o;
    o.method = Method::Verlet;
    o.dt = 0.005;
    o.verlet_scheme = VerletScheme::GrootWarren;
    o.verlet_lambda = 0.65;
    expect_identical_for_thread_counts({2, 3}, model, o, 0.5);
}

}  // namespace
}  // namespace mesotherm
