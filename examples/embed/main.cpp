// A free-standing 2D hex crystal heated from below: a host builds the system, chooses the
// physics and the integrator, runs it and reads the energy budget and the solver statistics.
#include <cstdio>

#include "mesotherm/error.hpp"
#include "mesotherm/simulation.hpp"

int main() try {
    using namespace mesotherm;
    LatticeSpec crystal;  // 8 x 4 hex cells = 64 particles, free surfaces on both axes
    crystal.cells = {8, 4, 1};
    crystal.boundary = {Boundary::Free, Boundary::Free, Boundary::Periodic};
    System system = System::from_lattice(crystal);
    system.set_uniform_temperature(0.05);
    Region bottom;  // the lowest row of particles
    bottom.hi[1] = system.positions().row(1).minCoeff() + 0.1;
    system.add_group("bottom", bottom);

    ModelOptions model;
    model.potential.mixing = MixingMode::Linear;  // alpha = 1 - T/Tc: bonds weaken as it warms
    model.dissipation_enabled = true;
    model.heat.conductivity = 1.0;
    GroupCondition heater;
    heater.group = "bottom";
    heater.hold_temperature = true;
    heater.temperature = 0.6;
    model.conditions.push_back(heater);

    IntegratorOptions integrator;  // defaults: cvode-bdf, rtol 1e-6
    Simulation sim(system, model, integrator);
    const double initial_total = sim.energy().total();
    sim.advance_to(10.0);

    const EnergyParts e = sim.energy();
    const EnergyFlows& f = sim.flows();
    const IntegratorStats s = sim.stats();
    std::printf("energy budget at t = %g (%s)\n", sim.time(), sim.integrator().description().c_str());
    std::printf("  kinetic %.6f  potential %.6f  thermal %.6f  total %.6f\n", e.kinetic, e.potential, e.thermal,
                e.total());
    std::printf("  dissipated %.6f  reservoir heat %.6f  closure defect %.2e\n", f.dissipated, f.reservoir_heat,
                f.closure_defect);
    std::printf("  balance: total change - supplied - closure defect = %.2e\n",
                e.total() - initial_total - f.supplied() - f.closure_defect);
    std::printf("solver: %lld steps, %lld failed, %lld rhs, %lld jacobians, %lld newton, %.3f s\n",
                (long long)s.steps, (long long)s.failed_steps, (long long)s.rhs_evaluations,
                (long long)s.jacobian_setups, (long long)s.newton_iterations, s.total_seconds);
    return 0;
} catch (const mesotherm::Error& error) {
    std::fprintf(stderr, "embed: %s\n", error.what());
    return 1;
}
