// `run.observables`: planes and regions measured with every frame (mesotherm/observables.hpp).
// An array of inline tables, each read strictly: its keys depend on its kind.
#include <string>
#include <vector>

#include <fmt/format.h>

#include "io/case_option_builders.hpp"
#include "io/case_sections.hpp"

namespace mesotherm {
namespace {

constexpr const char* axis_names[] = {"x", "y", "z"};

int parse_axis(SectionReader& entry, int dim) {
    const std::string name = entry.text("axis", "");
    for (int axis = 0; axis < dim; ++axis)
        if (name == axis_names[axis]) return axis;
    entry.fail("axis", fmt::format("'{}' is not an axis of this {}D case (\"x\", \"y\"{})", name, dim,
                                   dim == 3 ? ", \"z\"" : ""));
}

void forbid(SectionReader& entry, const char* key, const char* kinds) {
    if (entry.has(key)) entry.fail(key, std::string("only applies to kind = ") + kinds);
}

ObservableSpec read_entry(SectionReader& entry, const Case& c) {
    ObservableSpec spec;
    spec.name = entry.text("name", "");
    if (spec.name.empty()) entry.fail("name", "every observable needs a name");
    if (spec.name.find_first_of("./") != std::string::npos)
        entry.fail("name", "'" + spec.name + "' may not contain '.' or '/' (group observables are `<group>.<quantity>`)");
    for (const char* taken : reserved_observable_names)
        if (spec.name == taken) entry.fail("name", "'" + spec.name + "' is an observable every run writes");
    for (const GroupSpec& group : c.groups)
        if (group.condition.group == spec.name) entry.fail("name", "'" + spec.name + "' is a group's name");
    if (!entry.has("kind")) entry.fail("kind", "every observable needs a kind (" + doc_choices(enum_names(observable_kind_names)) + ")");
    spec.kind = entry.choice("kind", "", [](const std::string& name) {
        return parse_enum(observable_kind_names, name, "observable kind");
    });
    if (spec.kind == ObservableKind::MassFlux) {
        if (!entry.has("axis")) entry.fail("axis", "a mass_flux needs the plane's normal axis");
        if (!entry.has("at")) entry.fail("at", "a mass_flux needs the plane's coordinate");
        spec.axis = parse_axis(entry, c.system.dimension);
        spec.at = entry.real("at", 0.0);
        forbid(entry, "region", "\"molten_fraction\"");
    } else {
        if (entry.has("region")) spec.region = read_region(entry, c.system.dimension);
        forbid(entry, "axis", "\"mass_flux\"");
        forbid(entry, "at", "\"mass_flux\"");
    }
    entry.finish();
    return spec;
}

void read_observables(SectionReader& section, Case& c) {
    const TomlValue* list = section.raw("observables");
    if (list == nullptr) return;
    if (!list->is_array()) section.fail("observables", "expected an array of tables [{name = ..., kind = ...}, ...]");
    c.run.observables.clear();
    const auto& entries = list->as_array();
    for (std::size_t k = 0; k < entries.size(); ++k) {
        SectionReader entry(section.document(), fmt::format("run.observables[{}]", k + 1), &entries[k]);
        c.run.observables.push_back(read_entry(entry, c));
        for (std::size_t other = 0; other + 1 < c.run.observables.size(); ++other)
            if (c.run.observables[other].name == c.run.observables.back().name)
                entry.fail("name", "observable '" + c.run.observables.back().name + "' is defined twice");
    }
}

TomlValue observable_value(const ObservableSpec& spec, int dim) {
    TomlValue::table_type table;
    table["name"] = spec.name;
    table["kind"] = std::string(name_of(observable_kind_names, spec.kind));
    if (spec.kind == ObservableKind::MassFlux) {
        table["axis"] = std::string(axis_names[spec.axis]);
        table["at"] = spec.at;
    } else {
        TomlValue::table_type region;
        region["lo"] = vector_value(spec.region.lo, dim);
        region["hi"] = vector_value(spec.region.hi, dim);
        table["region"] = TomlValue(region);
    }
    return TomlValue(table);
}

}  // namespace

OptionSpec observables_option() {
    return custom_option(
        "run", "observables", "array of tables", "[]",
        "`kind = \"mass_flux\"`: `axis` (`\"x\"`, `\"y\"`, `\"z\"`) and `at` (number); "
        "`kind = \"molten_fraction\"`: `region` (as `[[group]]`); names unique, without `.` or `/`",
        "measured with every frame as `/observables/<name>` besides the energies and the per-group "
        "observables (docs/output.md, \"Observables\"): `mass_flux` is the net mass that crossed the plane "
        "x_axis = at (+axis counted positive, every periodic image of the plane) since the run started; "
        "`molten_fraction` the fraction of the particles in the region (box coordinates) with pair weight "
        "alpha(T) < 1/2",
        "[{name = \"throughput\", kind = \"mass_flux\", axis = \"x\", at = 1.5}]", read_observables,
        [](const Case& c, std::size_t) {
            TomlValue::array_type list;
            for (const ObservableSpec& spec : c.run.observables)
                list.push_back(observable_value(spec, c.system.dimension));
            return std::optional<TomlValue>(TomlValue(list));
        });
}

}  // namespace mesotherm
