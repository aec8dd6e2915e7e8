#pragma once
/// @file energy_budget.hpp
/// @brief Where the energy went: H = kinetic + potential + sum c T, and what crossed the boundary.
///
/// Dissipation moves energy from kinetic to thermal without changing H (sum q_i = 2 D). What
/// changes H is work done on the system (prescribed motion, external forces) and heat drawn
/// off into held-temperature groups. With a T-dependent potential under the paper closure H
/// also drifts by sum_i (dE/dT_i) dT_i/dt: imbalance() shows it.

#include "mesotherm/types.hpp"

namespace mesotherm {

/// Instantaneous rates of the accumulated quantities.
struct EnergyRates {
    double dissipation = 0.0;       ///< 2 D: mechanical power turned into heat
    double into_held = 0.0;         ///< heat flowing into held particles (conducted, and heating deposited there)
    double prescribed_power = 0.0;  ///< power of the forces that impose prescribed motion
    double external_power = 0.0;    ///< power of external forces on free particles
};

/// Time integrals of EnergyRates since the start of the run.
struct EnergyAccumulators {
    double dissipated = 0.0;        ///< integral of 2 D
    double into_held = 0.0;         ///< heat conducted across (into) held groups; leaves H
    double prescribed_work = 0.0;   ///< work of prescribed motion; enters H
    double external_work = 0.0;     ///< work of external forces; enters H

    /// Adds the trapezoidal integral over a step of length @p dt between rates @p start and @p end.
    void accumulate(const EnergyRates& start, const EnergyRates& end, double dt);
};

/// A snapshot of the energy and of what crossed the boundary so far.
struct EnergyBudget {
    double kinetic = 0.0;           ///< sum m |v|^2 / 2
    double potential = 0.0;         ///< E(x, T), an input
    double thermal = 0.0;           ///< sum c_i T_i
    EnergyAccumulators accumulated; ///< integrals since the start

    /// H = kinetic + potential + thermal.
    double total() const { return kinetic + potential + thermal; }
    /// (H - H_initial) - (work in - heat out since the start); zero up to integration error
    /// when the closure conserves energy.
    double imbalance(const EnergyBudget& initial) const;
};

/// Builds the snapshot from the state (masses N, velocities D x N, capacities N, temperatures N),
/// the potential energy and the accumulators.
EnergyBudget energy_budget(const ConstVectorRef& masses, const ConstMatrixRef& velocities,
                           const ConstVectorRef& capacities, const ConstVectorRef& temperatures,
                           double potential, const EnergyAccumulators& accumulated);

}  // namespace mesotherm
