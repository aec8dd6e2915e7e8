#include <filesystem>
#include <string>
#include <vector>

#include "io/case_sections.hpp"
#include "mesotherm/io/h5md_reader.hpp"

namespace mesotherm {
namespace {

Boundary parse_boundary(const std::string& name) {
    if (name == "periodic") return Boundary::Periodic;
    if (name == "free") return Boundary::Free;
    throw Error("unknown boundary '" + name + "' (expected \"periodic\" or \"free\")");
}

std::string axes_word(int dim) { return dim == 2 ? "2 entries (x, y)" : "3 entries (x, y, z)"; }

// `thermal_velocity = {temperature = T, seed = s}` or `{speed = u, seed = s}`.
void read_thermal_velocity(SectionReader& section, SystemSpec& system) {
    if (!section.has("thermal_velocity")) return;
    SectionReader table = section.table("thermal_velocity");
    ThermalVelocitySpec& spec = system.thermal_velocity;
    spec.enabled = true;
    const bool by_temperature = table.has("temperature");
    spec.by_speed = table.has("speed");
    spec.temperature = table.real("temperature", 0.0, Range::non_negative());
    spec.speed = table.real("speed", 0.0, Range::non_negative());
    spec.seed = static_cast<std::uint64_t>(table.integer("seed", 1, Range::non_negative()));
    table.finish();
    if (by_temperature == spec.by_speed)
        section.fail("thermal_velocity", "give exactly one of temperature or speed");
}

// The initial state file, relative to the case file; read once here so a bad file is
// reported while reading the case.
void read_initial_state(SectionReader& section, Case& result) {
    namespace fs = std::filesystem;
    SystemSpec& system = result.system;
    const std::string given = section.text("initial_state", "");
    system.initial_frame = section.integer("initial_frame", -1);
    if (given.empty()) return;
    fs::path path(given);
    if (path.is_relative()) path = fs::path(result.name).parent_path() / path;
    system.initial_state = fs::absolute(path).lexically_normal().string();
    try {
        const H5mdState state = read_state(system.initial_state, system.initial_frame);
        system.dimension = state.box.dim;
    } catch (const Error& error) {
        section.fail("initial_state", error.what());
    }
}

}  // namespace

void read_system_section(SectionReader& section, Case& result) {
    SystemSpec& system = result.system;
    if (section.has("initial_state")) {
        for (const char* key : {"lattice", "cells", "spacing", "boundary", "mass"})
            if (section.has(key))
                section.fail(key, "not used with system.initial_state (the file gives the particles, box and masses)");
        read_initial_state(section, result);
        const int dimension = section.integer("dimension", system.dimension, Range::between(2, 3));
        system.temperature_given = section.has("temperature");
        system.temperature = section.real("temperature", 0.0, Range::non_negative());
        read_thermal_velocity(section, system);
        section.finish();
        if (dimension != system.dimension)
            section.fail("dimension", "system.dimension = " + std::to_string(dimension) +
                                          " but the initial_state file is " +
                                          std::to_string(system.dimension) + "-dimensional");
        return;
    }
    // dimension and lattice each default from the other; neither given means the 2D hex case.
    const bool dimension_given = section.has("dimension");
    const bool lattice_given = section.has("lattice");
    const int dimension = section.integer("dimension", 2, Range::between(2, 3));
    const LatticeKind lattice = section.choice("lattice", to_string(reference_lattice(dimension)),
                                               parse_lattice_kind);
    system.dimension = lattice_given && !dimension_given ? lattice_dimension(lattice) : dimension;
    const int dim = system.dimension;

    const std::vector<int> cells = section.integers("cells", std::vector<int>(dim, dim == 2 ? 10 : 5),
                                                    Range::at_least(1));
    const double spacing = section.real("spacing", result.potential.r0, Range::positive());
    const std::vector<std::string> boundary =
        section.texts("boundary", std::vector<std::string>(dim, "periodic"));
    system.mass = section.real("mass", 1.0, Range::positive());
    system.temperature_given = section.has("temperature");
    system.temperature = section.real("temperature", 0.0, Range::non_negative());
    read_thermal_velocity(section, system);
    const bool frame_given = section.has("initial_frame");
    section.finish();
    if (frame_given) section.fail("initial_frame", "only used with system.initial_state");

    // Relations between keys, checked once every key is known to be spelled right.
    if (lattice_dimension(lattice) != dim)
        section.fail("lattice", "lattice '" + to_string(lattice) + "' is " +
                                    std::to_string(lattice_dimension(lattice)) +
                                    "-dimensional but system.dimension = " + std::to_string(dim));
    if (static_cast<int>(cells.size()) != dim)
        section.fail("cells", "needs " + axes_word(dim) + " in " + std::to_string(dim) + "D, got " +
                                  std::to_string(cells.size()));
    if (static_cast<int>(boundary.size()) != dim)
        section.fail("boundary", "needs " + axes_word(dim) + " in " + std::to_string(dim) + "D, got " +
                                     std::to_string(boundary.size()));

    system.lattice.kind = lattice;
    system.lattice.spacing = spacing;
    system.lattice.cells = {1, 1, 1};
    system.lattice.boundary = {Boundary::Periodic, Boundary::Periodic, Boundary::Periodic};
    for (int axis = 0; axis < dim; ++axis) {
        system.lattice.cells[axis] = cells[axis];
        try {
            system.lattice.boundary[axis] = parse_boundary(boundary[axis]);
        } catch (const Error& error) {
            section.fail("boundary", error.what());
        }
    }
}

}  // namespace mesotherm
