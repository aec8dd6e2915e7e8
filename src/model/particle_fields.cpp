#include "mesotherm/particle_fields.hpp"

namespace mesotherm {

const std::vector<ParticleFieldInfo>& particle_field_catalog() {
    static const std::vector<ParticleFieldInfo> catalog = {
        {"phase", "", &ParticleFields::pair_weight},
        {"potential_energy", "V0", &ParticleFields::potential_energy},
        {"density", "", &ParticleFields::density},
        {"heating_power", "V0 tau-1", &ParticleFields::heating_power},
        {"strain_rate", "tau-1", &ParticleFields::strain_rate},
    };
    return catalog;
}

const ParticleFieldInfo* find_particle_field(const std::string& name) {
    for (const ParticleFieldInfo& info : particle_field_catalog())
        if (name == info.name) return &info;
    return nullptr;
}

}  // namespace mesotherm
