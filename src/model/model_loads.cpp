// Model's per-particle loads for sums over groups (observables): the owned particles' share of
// a full evaluation; at the accepted step, the one step_accepted() has just made.
#include "mesotherm/error.hpp"
#include "model/model_impl.hpp"

namespace mesotherm {

ParticleLoads Model::local_loads(const double* y, double t) {
    Impl& m = *impl_;
    m.evaluate(t, y, RhsPart::Full);
    return {m.outputs.force.leftCols(m.owned), m.outputs.heat.head(m.owned),
            m.layout.velocities(y).leftCols(m.owned)};
}

ParticleLoads Model::accepted_loads() {
    const Impl& m = *impl_;
    require(!m.accepted_state.empty(), "model: accepted_loads before the first accepted step");
    const std::vector<double> state = m.accepted_state;  // evaluate() may replace what it points into
    return local_loads(state.data(), m.accepted_time);
}

void Model::sum_over_processes(double* /*values*/, int /*count*/) const {}

}  // namespace mesotherm
