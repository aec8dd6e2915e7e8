#include <filesystem>
#include <string>
#include <vector>

#include "io/case_option_builders.hpp"
#include "io/case_sections.hpp"
#include "mesotherm/io/h5md_reader.hpp"

namespace mesotherm {
namespace {

std::string axes_word(int dim) { return dim == 2 ? "2 entries (x, y)" : "3 entries (x, y, z)"; }

bool from_file(const Case& c) { return !c.system.initial_state.empty(); }

// A lattice block is built unless the particles come from a file or system.box holds bodies only.
bool builds_lattice(const Case& c) { return !from_file(c) && !c.system.box_given; }

// The keys the initial_state file replaces.
constexpr const char* lattice_keys[] = {"lattice", "cells", "spacing", "boundary", "mass"};

// The initial state file, relative to the case file; read once here so a bad file is
// reported while reading the case.
void read_initial_state(SectionReader& section, Case& result) {
    namespace fs = std::filesystem;
    if (!section.has("initial_state")) return;
    for (const char* key : lattice_keys)
        if (section.has(key))
            section.fail(key, "not used with system.initial_state (the file gives the particles, box and masses)");
    SystemSpec& system = result.system;
    const std::string given = section.text("initial_state", "");
    if (given.empty()) return;
    fs::path path(given);
    if (path.is_relative()) path = fs::path(result.name).parent_path() / path;
    system.initial_state = fs::absolute(path).lexically_normal().string();
    try {
        // initial_frame is declared before it is read: ask for it here, the file needs it.
        system.initial_frame = section.integer("initial_frame", -1);
        const H5mdState state = read_state(system.initial_state, system.initial_frame);
        system.dimension = state.box.dim;
    } catch (const Error& error) {
        section.fail("initial_state", error.what());
    }
}

void read_initial_frame(SectionReader& section, Case& result) {
    result.system.initial_frame = section.integer("initial_frame", -1);
    if (section.has("initial_frame") && !from_file(result))
        section.fail("initial_frame", "only used with system.initial_state");
}

// dimension and lattice each default from the other; neither given means the 2D hex case.
void read_dimension(SectionReader& section, Case& result) {
    SystemSpec& system = result.system;
    if (!from_file(result)) {
        system.dimension = section.integer("dimension", 2, Range::between(2, 3));
        return;
    }
    const int dimension = section.integer("dimension", system.dimension, Range::between(2, 3));
    if (dimension != system.dimension)
        section.fail("dimension", "system.dimension = " + std::to_string(dimension) + " but the initial_state file is " +
                                      std::to_string(system.dimension) + "-dimensional");
}

// system.box = {lo = [...], hi = [...]}: a box without a lattice block, for bodies only.
void read_box(SectionReader& section, Case& result) {
    if (!section.has("box")) return;
    SystemSpec& system = result.system;
    if (from_file(result)) section.fail("box", "not used with system.initial_state (the file gives the box)");
    for (const char* key : {"lattice", "cells", "spacing"})
        if (section.has(key))
            section.fail(key, "not used with system.box (the box holds no lattice block; [[body]] tables fill it)");
    SectionReader table = section.table("box");
    const std::vector<double> lo = table.reals("lo", {});
    const std::vector<double> hi = table.reals("hi", {});
    table.finish();
    if (!section.has("dimension") && (lo.size() == 2 || lo.size() == 3)) system.dimension = static_cast<int>(lo.size());
    const int dim = system.dimension;
    if (static_cast<int>(lo.size()) != dim) table.fail("lo", "needs " + axes_word(dim) + ", got " + std::to_string(lo.size()));
    if (static_cast<int>(hi.size()) != dim) table.fail("hi", "needs " + axes_word(dim) + ", got " + std::to_string(hi.size()));
    system.box_given = true;
    system.lattice.kind = reference_lattice(dim);  // unused without a block; kept consistent with D
    for (int axis = 0; axis < dim; ++axis) {
        if (!(lo[axis] < hi[axis])) table.fail("hi", "must be above lo on axis " + std::to_string(axis));
        system.box_lo[axis] = lo[axis];
        system.box_hi[axis] = hi[axis];
    }
}

std::optional<TomlValue> box_value(const Case& c, std::size_t) {
    if (!c.system.box_given) return std::nullopt;
    const std::size_t dim = static_cast<std::size_t>(c.system.dimension);
    TomlValue::table_type table;
    table["lo"] = toml_array(c.system.box_lo, dim);
    table["hi"] = toml_array(c.system.box_hi, dim);
    return TomlValue(table);
}

void read_lattice(SectionReader& section, Case& result) {
    if (!builds_lattice(result)) return;
    SystemSpec& system = result.system;
    const LatticeKind lattice =
        section.choice("lattice", to_string(reference_lattice(system.dimension)), parse_lattice_kind);
    if (section.has("lattice") && !section.has("dimension")) system.dimension = lattice_dimension(lattice);
    const int dim = system.dimension;
    if (lattice_dimension(lattice) != dim)
        section.fail("lattice", "lattice '" + to_string(lattice) + "' is " + std::to_string(lattice_dimension(lattice)) +
                                    "-dimensional but system.dimension = " + std::to_string(dim));
    system.lattice.kind = lattice;
}

void read_cells(SectionReader& section, Case& result) {
    if (!builds_lattice(result)) return;
    const int dim = result.system.dimension;
    const std::vector<int> cells =
        section.integers("cells", std::vector<int>(dim, dim == 2 ? 10 : 5), Range::at_least(1));
    if (static_cast<int>(cells.size()) != dim)
        section.fail("cells", "needs " + axes_word(dim) + " in " + std::to_string(dim) + "D, got " +
                                  std::to_string(cells.size()));
    result.system.lattice.cells = {1, 1, 1};
    for (int axis = 0; axis < dim; ++axis) result.system.lattice.cells[axis] = cells[axis];
}

void read_boundary(SectionReader& section, Case& result) {
    if (from_file(result)) return;
    const int dim = result.system.dimension;
    const std::vector<std::string> boundary =
        section.texts("boundary", std::vector<std::string>(dim, to_string(Boundary::Periodic)));
    if (static_cast<int>(boundary.size()) != dim)
        section.fail("boundary", "needs " + axes_word(dim) + " in " + std::to_string(dim) + "D, got " +
                                     std::to_string(boundary.size()));
    result.system.lattice.boundary = {Boundary::Periodic, Boundary::Periodic, Boundary::Periodic};
    for (int axis = 0; axis < dim; ++axis) {
        try {
            result.system.lattice.boundary[axis] = parse_boundary(boundary[axis]);
        } catch (const Error& error) {
            section.fail("boundary", error.what());
        }
    }
}

void read_thermal_velocity(SectionReader& section, Case& result) {
    result.system.thermal_velocity = read_thermal_velocity_table(section);
}

std::optional<TomlValue> thermal_velocity_value(const Case& c, std::size_t) {
    return thermal_velocity_toml(c.system.thermal_velocity);
}

// `"hex"` for the docs.
std::string quoted(const std::string& name) { return "`\"" + name + "\"`"; }

// The lattices of each dimension, for the docs: `"hex"`, `"square"` (2D); `"fcc"`, `"sc"` (3D).
std::string lattice_choices() {
    std::string text;
    for (const int dim : {2, 3}) {
        std::vector<std::string> names;
        for (const EnumName<LatticeKind>& entry : lattice_kind_names)
            if (entry.spelling == Spelling::Name && lattice_dimension(entry.value) == dim) names.push_back(entry.name);
        text += (text.empty() ? "" : "; ") + doc_choices(names) + " (" + std::to_string(dim) + "D)";
    }
    return text;
}

// Each boundary kind, for the docs: each `"periodic"` or `"free"`.
std::string boundary_choices() {
    std::string text;
    for (const std::string& name : enum_names(boundary_names)) text += (text.empty() ? "each " : " or ") + quoted(name);
    return text;
}

// A value written only for a lattice (not with an initial_state file).
template <class Make>
auto lattice_only(Make make) {
    return [make](const Case& c, std::size_t) -> std::optional<TomlValue> {
        if (from_file(c)) return std::nullopt;
        return make(c.system);
    };
}

// A value written only for a lattice block (neither an initial_state file nor system.box).
template <class Make>
auto lattice_block_only(Make make) {
    return [make](const Case& c, std::size_t) -> std::optional<TomlValue> {
        if (!builds_lattice(c)) return std::nullopt;
        return make(c.system);
    };
}

std::vector<std::string> boundary_texts(const SystemSpec& system) {
    std::vector<std::string> names;
    for (int axis = 0; axis < system.dimension; ++axis)
        names.push_back(to_string(system.lattice.boundary[axis]));
    return names;
}

}  // namespace

std::vector<OptionSpec> system_options() {
    const std::string s = "system";
    OptionSpec mass = real_option(s, "mass", MESOTHERM_CASE_FIELD(system.mass), Range::positive(),
                                  "mass of every particle", "2.0");
    mass.read = [](SectionReader& section, Case& c) {
        if (!from_file(c)) c.system.mass = section.real("mass", c.system.mass, Range::positive());
    };
    mass.value = lattice_only([](const SystemSpec& system) { return TomlValue(system.mass); });
    OptionSpec temperature = real_option(
        s, "temperature", MESOTHERM_CASE_FIELD(system.temperature), Range::non_negative(),
        "initial uniform temperature (units of V0 / k_B); also the default `--temperature` of `mesotherm probe` "
        "and `export lammps` (they take the initial state's temperatures: their mean, with a warning, when they "
        "differ). With `initial_state`: replaces the file's temperatures when given",
        "0.2");
    temperature.read = [](SectionReader& section, Case& c) {
        c.system.temperature_given = section.has("temperature");
        c.system.temperature = section.real("temperature", 0.0, Range::non_negative());
    };
    temperature.value = [](const Case& c, std::size_t) -> std::optional<TomlValue> {
        if (from_file(c) && !c.system.temperature_given) return std::nullopt;
        return TomlValue(c.system.temperature);
    };
    std::vector<OptionSpec> options = {
        custom_option(s, "initial_state", "string (path)", "none: build the lattice",
                      "an H5MD file written by mesotherm",
                      "start from a frame of this file instead of a lattice; relative to the case file's "
                      "directory. The box, masses, positions, velocities and temperatures come from the file (so "
                      "`lattice`, `cells`, `spacing`, `boundary` and `mass` are not allowed with it); NaN or "
                      "infinite values are rejected",
                      // The round-trip test's case lives in tests/data/h5md.
                      "\"small-run.h5\"", read_initial_state,
                      [](const Case& c, std::size_t) -> std::optional<TomlValue> {
                          if (!from_file(c)) return std::nullopt;
                          return TomlValue(c.system.initial_state);
                      }),
        custom_option(s, "initial_frame", "integer", "-1 (the last)", "a frame of the file; negative counts from the end",
                      "which frame of `initial_state`", "0", read_initial_frame,
                      [](const Case& c, std::size_t) -> std::optional<TomlValue> {
                          if (!from_file(c)) return std::nullopt;
                          return TomlValue(c.system.initial_frame);
                      })
            .with_context({"system.initial_state=\"small-run.h5\""}),
        custom_option(s, "dimension", "integer", "from `lattice` (or the `initial_state` file), else 2", "2 or 3",
                      "spatial dimension D", "3", read_dimension,
                      [](const Case& c, std::size_t) { return std::optional<TomlValue>(TomlValue(c.system.dimension)); }),
        custom_option(s, "box", "table `{lo = [...], hi = [...]}`", "none: the lattice block's box",
                      "D numbers each, lo < hi; not with `initial_state`, `lattice`, `cells`, `spacing`",
                      "a box with no lattice block: only the [[body]] tables fill it (docs/bodies.md); "
                      "`boundary` applies to it, `mass` and `temperature` are the bodies' defaults",
                      "{lo = [0.0, 0.0], hi = [12.0, 10.0]}", read_box, box_value)
            .with_context({"body.name=\"b\""}),
        custom_option(s, "lattice", "string",
                      quoted(to_string(reference_lattice(2))) + " in 2D, " + quoted(to_string(reference_lattice(3))) +
                          " in 3D",
                      lattice_choices(), "crystal to build; must match `dimension`",
                      "\"square\"", read_lattice,
                      lattice_block_only([](const SystemSpec& system) { return TomlValue(to_string(system.lattice.kind)); })),
        custom_option(s, "cells", "array of D integers", "10 per axis in 2D, 5 per axis in 3D", "each >= 1",
                      "conventional cells along x, y(, z)", "[6, 4]", read_cells,
                      lattice_block_only([](const SystemSpec& system) {
                          return toml_array(system.lattice.cells, static_cast<std::size_t>(system.dimension));
                      })),
        custom_option(s, "spacing", "number", "`potential.r0`", "> 0", "nearest-neighbour distance of the built crystal",
                      "1.05",
                      [](SectionReader& section, Case& c) {
                          if (builds_lattice(c))
                              c.system.lattice.spacing = section.real("spacing", c.potential.r0, Range::positive());
                      },
                      lattice_block_only([](const SystemSpec& system) { return TomlValue(system.lattice.spacing); })),
        custom_option(s, "boundary", "array of D strings", "all " + quoted(to_string(Boundary::Periodic)), boundary_choices(),
                      "boundary kind per axis", "[\"free\", \"periodic\"]", read_boundary,
                      lattice_only([](const SystemSpec& system) {
                          const std::vector<std::string> names = boundary_texts(system);
                          return toml_array(names, names.size());
                      })),
        std::move(mass),
        std::move(temperature),
        custom_option(s, "thermal_velocity", "table `{temperature = T}` or `{speed = u}`, plus `seed`",
                      "none (velocities 0, or the file's)", "T >= 0, u >= 0, seed integer >= 0 (default 1)",
                      "random Gaussian initial velocities, total momentum removed, scaled so that (1/N) sum m v^2 = "
                      "D T, or so the RMS speed is u. Same seed, same velocities",
                      "{temperature = 0.1, seed = 7}", read_thermal_velocity, thermal_velocity_value),
        custom_option(s, "gravity", "array of D numbers", "none", "finite",
                      "body force per unit mass: F = m g on every free velocity component of every particle "
                      "(its work is external work in the energy balance)",
                      "[0.0, -0.01]",
                      [](SectionReader& section, Case& c) {
                          if (!section.has("gravity")) return;
                          const std::vector<double> g = section.reals("gravity", {});
                          if (static_cast<int>(g.size()) != c.system.dimension)
                              section.fail("gravity", "needs " + std::to_string(c.system.dimension) + " entries in " +
                                                          std::to_string(c.system.dimension) + "D, got " +
                                                          std::to_string(g.size()));
                          c.model.gravity = Vec3::Zero();
                          for (int axis = 0; axis < c.system.dimension; ++axis) c.model.gravity[axis] = g[std::size_t(axis)];
                      },
                      [](const Case& c, std::size_t) -> std::optional<TomlValue> {
                          if (c.model.gravity.isZero(0.0)) return std::nullopt;
                          return toml_array(c.model.gravity, static_cast<std::size_t>(c.system.dimension));
                      }),
    };
    for (OptionSpec& option : options)
        if (option.key == "initial_state" || option.key == "lattice") option.takes_text = true;
    return options;
}

void read_system_section(SectionReader& section, Case& result) {
    read_declared_options("system", section, result);
    section.finish();
}

// `thermal_velocity = {temperature = T, seed = s}` or `{speed = u, seed = s}`.
ThermalVelocitySpec read_thermal_velocity_table(SectionReader& section) {
    ThermalVelocitySpec spec;
    if (!section.has("thermal_velocity")) return spec;
    SectionReader table = section.table("thermal_velocity");
    spec.enabled = true;
    const bool by_temperature = table.has("temperature");
    spec.by_speed = table.has("speed");
    spec.temperature = table.real("temperature", 0.0, Range::non_negative());
    spec.speed = table.real("speed", 0.0, Range::non_negative());
    spec.seed = static_cast<std::uint64_t>(table.integer("seed", 1, Range::non_negative()));
    table.finish();
    if (by_temperature == spec.by_speed) section.fail("thermal_velocity", "give exactly one of temperature or speed");
    return spec;
}

std::optional<TomlValue> thermal_velocity_toml(const ThermalVelocitySpec& spec) {
    if (!spec.enabled) return std::nullopt;
    TomlValue::table_type table;
    if (spec.by_speed)
        table["speed"] = TomlValue(spec.speed);
    else
        table["temperature"] = TomlValue(spec.temperature);
    table["seed"] = TomlValue(static_cast<std::int64_t>(spec.seed));
    return TomlValue(table);
}

}  // namespace mesotherm
