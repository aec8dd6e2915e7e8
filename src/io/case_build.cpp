// build_system: the initial System a case describes (lattice or initial_state file, then
// the bodies), with masses, temperatures, thermal velocities and groups.
#include <algorithm>
#include <cmath>
#include <random>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/h5md_reader.hpp"

namespace mesotherm {
namespace {

// The box given as system.box: no lattice block, the bodies fill it.
Box explicit_box(const SystemSpec& spec) {
    Box box;
    box.dim = spec.dimension;
    box.lo = spec.box_lo;
    box.hi = spec.box_hi;
    box.boundary = spec.lattice.boundary;
    return box;
}

System particles_of(const Case& c) {
    const SystemSpec& spec = c.system;
    if (spec.box_given) return System(explicit_box(spec));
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
void apply_thermal_velocities(const ThermalVelocitySpec& spec, Matrix& v, const Vector& m) {
    const int n = static_cast<int>(v.cols());
    const int dim = static_cast<int>(v.rows());
    std::mt19937_64 generator(spec.seed);
    std::normal_distribution<double> normal(0.0, 1.0);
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

// The body's particles get thermal velocities of their own (momentum-free within the
// body), on top of the body's velocity.
void apply_body_thermal_velocities(const BodyCaseSpec& body, const BodyPlacement& placement, System& system) {
    if (!body.thermal_velocity.enabled || placement.members.empty()) return;
    const Eigen::Index first = placement.members.front(), count = static_cast<Eigen::Index>(placement.members.size());
    Matrix v = system.velocities().middleCols(first, count);
    const Vector m = system.masses().segment(first, count);
    apply_thermal_velocities(body.thermal_velocity, v, m);
    v.colwise() += body.body.velocity.head(system.dim());
    system.velocities().middleCols(first, count) = v;
}

// The members of a group that names a body: that body's particles inside the group's region.
std::vector<int> body_members_in_region(const Case& c, const GroupSpec& group, const System& system,
                                        const std::vector<BodyPlacement>& placements) {
    std::vector<int> members;
    for (std::size_t k = 0; k < c.bodies.size(); ++k) {
        if (c.bodies[k].body.name != group.body) continue;
        for (int i : placements[k].members)
            if (group.region.contains(system.positions().col(i).data(), system.dim())) members.push_back(i);
    }
    return members;
}

// The group of each material's particles (ModelOptions::materials names it): the particles of
// every body made of it.
void add_material_groups(const Case& c, const std::vector<BodyPlacement>& placements, System& system) {
    for (const MaterialAssignment& assignment : c.model.materials) {
        std::vector<int> members;
        for (std::size_t k = 0; k < c.bodies.size(); ++k)
            if (c.bodies[k].material == assignment.group)
                members.insert(members.end(), placements[k].members.begin(), placements[k].members.end());
        std::sort(members.begin(), members.end());
        require(!members.empty(), "material '" + assignment.group + "': its bodies hold no particle");
        system.add_group(assignment.group, std::move(members));
    }
}

}  // namespace

Box initial_box(const Case& c) {
    const SystemSpec& spec = c.system;
    if (spec.box_given) return explicit_box(spec);
    if (spec.initial_state.empty()) return make_lattice(spec.lattice).box;
    return read_state(spec.initial_state, spec.initial_frame).box;
}

System build_system(const Case& c, std::vector<BodyPlacement>* placements) {
    try {
        System system = particles_of(c);
        if (c.system.thermal_velocity.enabled && system.size() > 0)
            apply_thermal_velocities(c.system.thermal_velocity, system.velocities(), system.masses());
        std::vector<BodyPlacement> placed;
        for (const BodyCaseSpec& body : c.bodies) {
            placed.push_back(place_body(system, body.body));
            apply_body_thermal_velocities(body, placed.back(), system);
        }
        add_material_groups(c, placed, system);
        for (const GroupSpec& group : c.groups) {
            const std::string& name = group.condition.group;
            for (const MaterialAssignment& material : c.model.materials)
                require(material.group != name, "group '" + name + "': the name is taken by material '" + name +
                                                    "' (its particles form a group of that name)");
            const Group& added = group.body.empty()
                                     ? system.add_group(name, group.region)
                                     : system.add_group(name, body_members_in_region(c, group, system, placed));
            require(!added.members.empty(), "group '" + name + "': its region selects no particle" +
                                                (group.body.empty() ? "" : " of body '" + group.body + "'"));
        }
        if (placements != nullptr) *placements = std::move(placed);
        system.validate(0.5 * c.potential.r0);
        return system;
    } catch (const Error& error) {
        throw Error(c.name + ": system: " + error.what());
    }
}

}  // namespace mesotherm
