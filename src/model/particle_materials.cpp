#include "model/particle_materials.hpp"

#include "mesotherm/error.hpp"

namespace mesotherm {

std::vector<int> material_of_particles(const System& system, const std::vector<MaterialAssignment>& materials) {
    std::vector<int> index(std::size_t(system.size()), -1);
    for (std::size_t k = 0; k < materials.size(); ++k) {
        for (int i : system.group(materials[k].group).members) {
            int& slot = index[std::size_t(i)];
            require(slot < 0, "particle " + std::to_string(i) + " is of two materials, '" +
                                  materials[std::size_t(slot < 0 ? 0 : slot)].material.name + "' and '" +
                                  materials[k].material.name + "'");
            slot = static_cast<int>(k);
        }
    }
    return index;
}

Vector assign_particle_materials(const System& system, ModelOptions& options) {
    const int n = system.size();
    PotentialParams& potential = options.potential;
    DissipationParams& dissipation = options.dissipation;
    HeatParams& heat = options.heat;
    potential.particle_Tm.clear();
    potential.particle_width.clear();
    dissipation.particle_eta.clear();
    dissipation.particle_zeta.clear();
    heat.particle_conductivity.clear();
    if (options.materials.empty()) return Vector::Constant(n, heat.capacity);
    const Material fallback = options.default_material();
    const std::vector<int> index = material_of_particles(system, options.materials);
    Vector capacity(n);
    for (int i = 0; i < n; ++i) {
        const int k = index[std::size_t(i)];
        const Material& m = k < 0 ? fallback : options.materials[std::size_t(k)].material;
        potential.particle_Tm.push_back(m.Tm);
        potential.particle_width.push_back(m.width);
        dissipation.particle_eta.push_back(m.eta);
        dissipation.particle_zeta.push_back(m.zeta);
        heat.particle_conductivity.push_back(m.conductivity);
        capacity[i] = m.capacity;
    }
    return capacity;
}

}  // namespace mesotherm
