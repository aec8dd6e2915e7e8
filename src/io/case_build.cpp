// build_system: the initial System a case describes (lattice or initial_state file), with
// masses, temperatures, thermal velocities and groups.
#include <cmath>
#include <random>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/h5md_reader.hpp"

namespace mesotherm {
namespace {

System particles_of(const Case& c) {
    const SystemSpec& spec = c.system;
    if (spec.initial_state.empty()) {
        System system = System::from_lattice(spec.lattice);
        system.set_uniform_mass(spec.mass);
        system.set_uniform_temperature(spec.temperature);
        return system;
    }
    const H5mdState state = read_state(spec.initial_state, spec.initial_frame);
    System system(state.box, state.frame.positions);
    system.velocities() = state.frame.velocities;
    system.temperatures() = state.frame.temperatures;
    system.masses() = state.masses;
    if (spec.temperature_given) system.set_uniform_temperature(spec.temperature);
    return system;
}

// Gaussian velocities, total momentum removed, then scaled to the requested kinetic
// temperature (1/N) sum m |v|^2 = D T or RMS speed.
void apply_thermal_velocities(const ThermalVelocitySpec& spec, System& system) {
    const int n = system.size();
    const int dim = system.dim();
    std::mt19937_64 generator(spec.seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    Matrix& v = system.velocities();
    const Vector& m = system.masses();
    for (int i = 0; i < n; ++i)
        for (int a = 0; a < dim; ++a) v(a, i) = normal(generator) / std::sqrt(m[i]);
    const Eigen::VectorXd momentum = v * m;
    const Eigen::VectorXd drift = momentum / m.sum();
    v.colwise() -= drift;
    const double mean_square = v.colwise().squaredNorm().mean();
    const double mean_twice_kinetic = (v.colwise().squaredNorm().transpose().cwiseProduct(m)).mean();
    double scale = 0.0;
    if (spec.by_speed && mean_square > 0.0) scale = spec.speed / std::sqrt(mean_square);
    if (!spec.by_speed && mean_twice_kinetic > 0.0)
        scale = std::sqrt(dim * spec.temperature / mean_twice_kinetic);
    v *= scale;
}

}  // namespace

System build_system(const Case& c) {
    try {
        System system = particles_of(c);
        if (c.system.thermal_velocity.enabled && system.size() > 0)
            apply_thermal_velocities(c.system.thermal_velocity, system);
        for (const GroupSpec& group : c.groups) {
            const Group& added = system.add_group(group.condition.group, group.region);
            require(!added.members.empty(),
                    "group '" + group.condition.group + "': its region selects no particle");
        }
        system.validate(0.5 * c.potential.r0);
        return system;
    } catch (const Error& error) {
        throw Error(c.name + ": system: " + error.what());
    }
}

}  // namespace mesotherm
