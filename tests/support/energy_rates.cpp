#include "support/energy_rates.hpp"

namespace mesotherm::testing {

EnergyRates energy_rates(Model& model, double t, const Vector& y) {
    Vector f(y.size());
    model.rhs(t, y.data(), f.data(), RhsPart::Full);
    const double h = 1e-5;
    const Vector yp = y + h * f, ym = y - h * f;
    EnergyRates rates;
    // H may depend on t itself (a moving wall): it is evaluated at t +- h.
    rates.along_flow = (model.energy(t + h, yp.data()) - model.energy(t - h, ym.data())) / (2 * h);
    const double dt = 1e-7;
    model.reset_flows(t, y.data());
    model.step_accepted(t + dt, y.data());
    rates.flows = model.flows();
    rates.of_flows = (rates.flows.supplied() + rates.flows.closure_defect) / dt;
    return rates;
}

}  // namespace mesotherm::testing
