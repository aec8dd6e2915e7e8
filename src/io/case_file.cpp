#include "mesotherm/io/case_file.hpp"

#include <algorithm>
#include <fstream>

#include <fmt/format.h>
#include <sstream>

#include "io/case_document.hpp"
#include "io/case_schema.hpp"
#include "io/case_section_reader.hpp"
#include "io/case_sections.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/io/case_schema.hpp"

namespace mesotherm {
namespace {

/// A section this version reads, in reading order (later readers may use earlier results).
/// Exactly one of read (a `[table]`) and read_array (`[[array of tables]]`) is set.
struct SectionEntry {
    const char* name;
    void (*read)(SectionReader&, Case&);
    void (*read_array)(const CaseDocument&, Case&);
};

constexpr SectionEntry known_sections[] = {
    {"potential", read_potential_section, nullptr},
    {"system", read_system_section, nullptr},
    {"dissipation", read_dissipation_section, nullptr},
    {"heat", read_heat_section, nullptr},
    {"material", nullptr, read_material_array},
    {"body", nullptr, read_body_array},
    {"group", nullptr, read_group_array},
    {"wall", nullptr, read_wall_array},
    {"integrator", read_integrator_section, nullptr},
    {"run", read_run_section, nullptr},
};

std::string known_section_list() {
    std::string list;
    for (const SectionEntry& entry : known_sections) {
        const std::string shown = entry.read_array ? "[[" + std::string(entry.name) + "]]"
                                                   : "[" + std::string(entry.name) + "]";
        list += (list.empty() ? "" : ", ") + shown;
    }
    return list;
}

bool is_known(const std::string& name) {
    for (const SectionEntry& entry : known_sections)
        if (name == entry.name) return true;
    return false;
}

void reject_unknown_sections(const CaseDocument& document) {
    for (const auto& entry : document.top_level()) {
        const std::string& name = entry.first;
        if (is_known(name)) continue;
        const TomlValue& value = entry.second;
        const bool array_of_tables = value.is_array() && !value.as_array().empty() &&
                                     value.as_array().front().is_table();
        const std::string shown = array_of_tables ? "[[" + name + "]]" : "[" + name + "]";
        if (!value.is_table() && !array_of_tables)
            document.fail(name, &value,
                          "top-level keys are not allowed; put it in a section such as " +
                              known_section_list());
        document.fail(shown, &value, "unknown section (known: " + known_section_list() + ")");
    }
}

// The value of @p key in the k-th entry of array section @p section (for a message's line).
const TomlValue* entry_value(const CaseDocument& document, const std::string& section, std::size_t k,
                             const std::string& key) {
    const TomlValue* entries = document.find_section(section);
    if (entries == nullptr || !entries->is_array() || k >= entries->as_array().size()) return nullptr;
    const TomlValue& entry = entries->as_array()[k];
    if (!entry.is_table() || entry.as_table().count(key) == 0) return nullptr;
    return &entry.as_table().at(key);
}

// Each body must hold a site of the box, and its kernels must reach its lattice's neighbours.
void check_bodies(const CaseDocument& document, const Case& result) {
    if (result.system.box_given && result.bodies.empty()) {
        const TomlValue* system = document.find_section("system");
        const TomlValue* box = system != nullptr && system->is_table() && system->as_table().count("box")
                                   ? &system->as_table().at("box")
                                   : nullptr;
        document.fail("system.box", box, "needs at least one [[body]] (the box holds no lattice block)");
    }
    if (result.bodies.empty()) return;
    const Box box = initial_box(result);
    for (std::size_t k = 0; k < result.bodies.size(); ++k) {
        const BodySpec& body = result.bodies[k].body;
        const std::string entry = "body[" + std::to_string(k + 1) + "]";
        Eigen::Index sites = 0;
        try {
            sites = body_sites(body, box).cols();
        } catch (const Error& error) {
            document.fail(entry + ".shape", entry_value(document, "body", k, "shape"), error.what());
        }
        if (sites == 0)
            document.fail(entry + ".shape", entry_value(document, "body", k, "shape"),
                          "body '" + body.name + "' holds no lattice site inside the system box");
        const double spacing = body.spacing / result.potential.r0;
        const auto reach = [&](const char* key, double radius) {
            if (radius <= spacing)
                document.fail(key, nullptr,
                              fmt::format("radius {} r0 does not reach the nearest neighbours at "
                                          "{}.spacing = {} r0",
                                          radius, entry, spacing));
        };
        reach("potential.kernel_radius", result.potential.kernel_radius);
        if (result.model.dissipation_enabled) reach("dissipation.radius", result.model.dissipation.radius);
        if (result.model.heat.conductivity > 0.0) reach("heat.radius", result.model.heat.radius);
    }
}

// A shape wall must fit the box along its periodic axes (the reader checks a plane's normal).
void check_shape_walls(const CaseDocument& document, const Case& result) {
    const std::vector<WallParams>& walls = result.model.walls;
    if (std::none_of(walls.begin(), walls.end(), [](const WallParams& w) { return w.shape.has_value(); })) return;
    const Box box = initial_box(result);
    for (std::size_t k = 0; k < walls.size(); ++k) {
        if (!walls[k].shape) continue;
        try {
            check_wall_fits(walls[k], box);
        } catch (const Error& error) {
            const std::string entry = "wall[" + std::to_string(k + 1) + "]";
            document.fail(entry + ".shape", entry_value(document, "wall", k, "shape"), error.what());
        }
    }
}

// Checks that need several sections, then builds the initial System once so that every
// problem with the particles is found before a command writes anything.
void check_relations(CaseDocument& document, Case& result) {
    ModelOptions& model = result.model;
    model.potential = result.potential;
    model.conditions.clear();
    for (const GroupSpec& group : result.groups) model.conditions.push_back(group.condition);
    try {
        model.validate();
    } catch (const Error& error) {
        document.fail("case", nullptr, error.what());
    }
    if (result.system.initial_state.empty() && !result.system.box_given) {
        // Kernels are in units of r0 and must reach the nearest neighbours of the crystal.
        const double spacing = result.system.lattice.spacing / result.potential.r0;
        const auto reach = [&](const char* key, double radius) {
            if (radius <= spacing)
                document.fail(key, nullptr,
                              fmt::format("radius {} r0 does not reach the nearest neighbours at "
                                          "system.spacing = {} r0",
                                          radius, spacing));
        };
        reach("potential.kernel_radius", result.potential.kernel_radius);
        if (model.dissipation_enabled) reach("dissipation.radius", model.dissipation.radius);
        if (model.heat.conductivity > 0.0) reach("heat.radius", model.heat.radius);
    }
    check_bodies(document, result);
    check_shape_walls(document, result);
    build_system(result);
}

}  // namespace

std::string Case::annotated_text() const {
    std::string text = source_text;
    if (!text.empty() && text.back() != '\n') text += '\n';
    if (!overrides.empty()) {
        text += "\n# Overrides applied on top of this file (--set):\n";
        for (const std::string& assignment : overrides) text += "#   " + assignment + "\n";
    }
    return text;
}

Case parse_case(const std::string& toml_text, const std::string& name,
                const std::vector<std::string>& overrides) {
    CaseDocument document(toml_text, name);
    const auto takes_text = [](const std::string& section, const std::string& key) {
        const OptionSpec* option = find_option(section, key);
        return option != nullptr && option->takes_text;
    };
    for (const std::string& assignment : overrides) document.apply_override(assignment, takes_text);
    reject_unknown_sections(document);

    Case result;
    result.name = name;
    result.source_text = toml_text;
    result.overrides = overrides;
    for (const SectionEntry& entry : known_sections) {
        if (entry.read_array) {
            entry.read_array(document, result);
            continue;
        }
        SectionReader section(document, entry.name);
        entry.read(section, result);
    }
    check_relations(document, result);
    // Every option at its value, so the text means the same whatever the case is later
    // called and whatever later versions choose as defaults.
    result.run_text = resolved_case_text(result);
    return result;
}

Case load_case(const std::string& path, const std::vector<std::string>& overrides) {
    std::ifstream file(path, std::ios::binary);
    require(static_cast<bool>(file), path + ": cannot open case file");
    std::ostringstream text;
    text << file.rdbuf();
    require(!file.bad(), path + ": cannot read case file");
    return parse_case(text.str(), path, overrides);
}

}  // namespace mesotherm
