// The one place that chooses between the serial and the distributed model.
#include "mesotherm/particle_model.hpp"

#include "mesotherm/model.hpp"
#include "mesotherm/parallel/communicator.hpp"
#include "mesotherm/parallel/distributed_model.hpp"

namespace mesotherm {

bool ParticleModel::is_root() const { return communicator() == nullptr || communicator()->is_root(); }

std::unique_ptr<ParticleModel> make_particle_model(const System& system, const ModelOptions& options,
                                                   const Communicator* communicator) {
    // One process needs no ghosts, no halo and no collectives: the serial model is that run.
    if (communicator == nullptr || communicator->size() == 1) return std::make_unique<Model>(system, options);
    return std::make_unique<DistributedModel>(system, options, *communicator);
}

}  // namespace mesotherm
