// Model's per-particle loads for sums over groups (observables): the owned particles' share of
// the last full evaluation, which step_accepted() has usually just made at the same state.
#include "model/model_impl.hpp"

namespace mesotherm {

ParticleLoads Model::local_loads(const double* y, double t) {
    Impl& m = *impl_;
    m.evaluate(t, y, RhsPart::Full);
    return {m.outputs.force.leftCols(m.owned), m.outputs.heat.head(m.owned)};
}

void Model::sum_over_processes(double* /*values*/, int /*count*/) const {}

}  // namespace mesotherm
