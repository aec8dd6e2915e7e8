#pragma once
// The energy balance at one state: dH/dt along the flow against the rate the model's energy
// flows account (the check every new load or wall must pass).

#include "mesotherm/model.hpp"

namespace mesotherm::testing {

struct EnergyRates {
    double along_flow = 0.0;  ///< dH/dt along f(t, y), by central differences of H in (t, y)
    double of_flows = 0.0;    ///< (supplied + closure defect) / dt over one short accepted step
    EnergyFlows flows;        ///< the flows over that step
};

/// The two rates of @p model at time @p t and state @p y (resets the model's flows).
EnergyRates energy_rates(Model& model, double t, const Vector& y);

}  // namespace mesotherm::testing
