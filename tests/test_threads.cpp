// Owner-computes loops give the same bits for any thread count: whole trajectories with 1, 2 and
// 3 OpenMP threads are identical, for an implicit viscous, conducting run and for Verlet.

#include <gtest/gtest.h>

#include <omp.h>

#include <cstring>
#include <vector>

#include "mesotherm/simulation.hpp"
#include "support/configurations.hpp"

namespace mesotherm {
namespace {

System hot_floor_slab() {
    LatticeSpec spec = testing::small_spec(2, 6, false);
    spec.cells = {10, 6, 1};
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

std::vector<double> final_state(int threads, const ModelOptions& model, const IntegratorOptions& integrator) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    Simulation sim(hot_floor_slab(), model, integrator);
    sim.advance_to(1.0);
    omp_set_num_threads(before);
    const double* y = sim.state();
    return std::vector<double>(y, y + sim.layout().size());
}

void expect_identical_for_any_thread_count(const ModelOptions& model, const IntegratorOptions& integrator) {
    const std::vector<double> one = final_state(1, model, integrator);
    for (int threads : {2, 3}) {
        const std::vector<double> many = final_state(threads, model, integrator);
        ASSERT_EQ(many.size(), one.size());
        EXPECT_EQ(std::memcmp(many.data(), one.data(), sizeof(double) * one.size()), 0)
            << threads << " threads changed the trajectory";
    }
}

TEST(Threads, ImplicitViscousConductingRunIsBitwiseTheSameForAnyThreadCount) {
    IntegratorOptions o;
    o.method = Method::CvodeBdf;
    o.rtol = 1e-6;
    expect_identical_for_any_thread_count(viscous_conducting(), o);
}

TEST(Threads, GmresRunIsBitwiseTheSameForAnyThreadCount) {
    IntegratorOptions o;
    o.method = Method::CvodeBdf;
    o.linear_solver = LinearSolver::Gmres;
    o.rtol = 1e-6;
    expect_identical_for_any_thread_count(viscous_conducting(), o);
}

TEST(Threads, VerletRunIsBitwiseTheSameForAnyThreadCount) {
    ModelOptions model = viscous_conducting();
    model.dissipation.eta = model.dissipation.zeta = 0.1;
    IntegratorOptions o;
    o.method = Method::Verlet;
    o.dt = 0.005;
    expect_identical_for_any_thread_count(model, o);
}

}  // namespace
}  // namespace mesotherm
