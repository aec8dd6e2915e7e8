#include "mesotherm/physics/energy_budget.hpp"

#include "mesotherm/error.hpp"

namespace mesotherm {

void EnergyAccumulators::accumulate(const EnergyRates& start, const EnergyRates& end, double dt) {
    const double half = 0.5 * dt;
    dissipated += half * (start.dissipation + end.dissipation);
    into_held += half * (start.into_held + end.into_held);
    prescribed_work += half * (start.prescribed_power + end.prescribed_power);
    external_work += half * (start.external_power + end.external_power);
}

double EnergyBudget::imbalance(const EnergyBudget& initial) const {
    const double work_in = (accumulated.prescribed_work - initial.accumulated.prescribed_work) +
                           (accumulated.external_work - initial.accumulated.external_work);
    const double heat_out = accumulated.into_held - initial.accumulated.into_held;
    return (total() - initial.total()) - (work_in - heat_out);
}

EnergyBudget energy_budget(const ConstVectorRef& masses, const ConstMatrixRef& velocities,
                           const ConstVectorRef& capacities, const ConstVectorRef& temperatures,
                           double potential, const EnergyAccumulators& accumulated) {
    require(velocities.cols() == masses.size() && capacities.size() == masses.size() &&
                temperatures.size() == masses.size(),
            "energy budget: masses, velocities, capacities and temperatures need one entry per particle");
    EnergyBudget budget;
    budget.kinetic = 0.5 * (velocities.colwise().squaredNorm().transpose().array() * masses.array()).sum();
    budget.potential = potential;
    budget.thermal = capacities.dot(temperatures);
    budget.accumulated = accumulated;
    return budget;
}

}  // namespace mesotherm
