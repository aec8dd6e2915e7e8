#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "io/case_option_builders.hpp"
#include "io/case_sections.hpp"

namespace mesotherm {
namespace {

// A D-vector given as an array of D numbers (velocity, force).
Vec3 read_vector(SectionReader& group, const std::string& key, int dim) {
    const std::vector<double> entries = group.reals(key, {});
    if (static_cast<int>(entries.size()) != dim)
        group.fail(key, "needs " + std::to_string(dim) + " entries in " + std::to_string(dim) + "D, got " +
                            std::to_string(entries.size()));
    Vec3 vector = Vec3::Zero();
    for (int axis = 0; axis < dim; ++axis) vector[axis] = entries[axis];
    return vector;
}

// The entry being read is the last of Case::groups.
GroupSpec& current(Case& c) { return c.groups.back(); }

}  // namespace

// region = {lo = [...], hi = [...]}: missing keys or trailing entries are unbounded, and
// -inf / inf may stand for an open side.
Region read_region(SectionReader& group, int dim) {
    Region region;
    SectionReader table = group.table("region");
    const std::vector<double> lo = table.reals("lo", {}, true);
    const std::vector<double> hi = table.reals("hi", {}, true);
    table.finish();
    if (static_cast<int>(lo.size()) > dim) table.fail("lo", "has more than " + std::to_string(dim) + " entries");
    if (static_cast<int>(hi.size()) > dim) table.fail("hi", "has more than " + std::to_string(dim) + " entries");
    for (std::size_t axis = 0; axis < lo.size(); ++axis) region.lo[axis] = std::max(lo[axis], -1e300);
    for (std::size_t axis = 0; axis < hi.size(); ++axis) region.hi[axis] = std::min(hi[axis], 1e300);
    for (int axis = 0; axis < dim; ++axis)
        if (region.lo[axis] > region.hi[axis])
            table.fail("lo", "lo > hi on axis " + std::to_string(axis));
    return region;
}

// A D-vector as a TOML array; unbounded region sides as -inf / inf.
TomlValue vector_value(const Vec3& vector, int dim) {
    TomlValue::array_type entries;
    for (int axis = 0; axis < dim; ++axis) {
        const double x = vector[axis];
        entries.emplace_back(x <= -1e300 ? -INFINITY : x >= 1e300 ? INFINITY : x);
    }
    return TomlValue(entries);
}

std::vector<OptionSpec> group_options() {
    const std::string g = "group";
    OptionSpec name = custom_option(
        g, "name", "string", "required", "unique", "group name", "\"left\"",
        [](SectionReader& group, Case& c) { current(c).condition.group = group.text("name", ""); },
        [](const Case& c, std::size_t k) { return std::optional<TomlValue>(TomlValue(c.groups[k].condition.group)); });
    name.takes_text = true;
    return {
        std::move(name),
        custom_option(g, "region", "table `{lo = [...], hi = [...]}`", "everything",
                      "up to D numbers each; `-inf`/`inf` allowed; lo <= hi",
                      "particles with lo <= x <= hi on each axis; a missing `lo`/`hi`, or missing trailing entries, "
                      "are unbounded. Must select at least one particle",
                      "{lo = [-inf, 2.0], hi = [4.0, inf]}",
                      [](SectionReader& group, Case& c) {
                          if (group.has("region")) current(c).region = read_region(group, c.system.dimension);
                      },
                      [](const Case& c, std::size_t k) {
                          TomlValue::table_type region;
                          region["lo"] = vector_value(c.groups[k].region.lo, c.system.dimension);
                          region["hi"] = vector_value(c.groups[k].region.hi, c.system.dimension);
                          return std::optional<TomlValue>(TomlValue(region));
                      }),
        custom_option(g, "body", "string", "none: any particle", "the name of a [[body]]",
                      "only that body's particles (those inside `region` when both are given)", "\"b\"",
                      [](SectionReader& group, Case& c) {
                          const std::string body = group.text("body", "");
                          if (!group.has("body")) return;
                          bool known = false;
                          for (const BodyCaseSpec& entry : c.bodies) known = known || entry.body.name == body;
                          if (!known) group.fail("body", "no [[body]] is named '" + body + "'");
                          current(c).body = body;
                      },
                      [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
                          if (c.groups[k].body.empty()) return std::nullopt;
                          return TomlValue(c.groups[k].body);
                      })
            .with_context({"body.name=\"b\"", "system.box={lo = [0.0, 0.0], hi = [12.0, 10.0]}"}),
        custom_option(g, "velocity", "array of D numbers", "not held", "finite",
                      "held velocity: the group moves rigidly at this velocity (a moving wall, or `[0, 0]` to clamp it)",
                      "[0.5, 0.0]",
                      [](SectionReader& group, Case& c) {
                          GroupCondition& condition = current(c).condition;
                          condition.hold_velocity = group.has("velocity");
                          if (condition.hold_velocity)
                              condition.velocity = read_vector(group, "velocity", c.system.dimension);
                      },
                      [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
                          const GroupCondition& condition = c.groups[k].condition;
                          if (!condition.hold_velocity) return std::nullopt;
                          return vector_value(condition.velocity, c.system.dimension);
                      }),
        custom_option(g, "temperature", "number", "not held", ">= 0",
                      "held temperature: the group is a heat reservoir", "0.3",
                      [](SectionReader& group, Case& c) {
                          GroupCondition& condition = current(c).condition;
                          condition.hold_temperature = group.has("temperature");
                          condition.temperature = group.real("temperature", 0.0, Range::non_negative());
                      },
                      [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
                          const GroupCondition& condition = c.groups[k].condition;
                          if (!condition.hold_temperature) return std::nullopt;
                          return TomlValue(condition.temperature);
                      }),
        custom_option(g, "force", "array of D numbers", "none", "finite",
                      "external force on each free particle of the group", "[0.0, -0.1]",
                      [](SectionReader& group, Case& c) {
                          if (group.has("force")) current(c).condition.force = read_vector(group, "force", c.system.dimension);
                      },
                      [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
                          const Vec3& force = c.groups[k].condition.force;
                          if (force.isZero(0.0)) return std::nullopt;
                          return vector_value(force, c.system.dimension);
                      }),
    };
}

void read_group_array(const CaseDocument& document, Case& result) {
    const TomlValue* groups = document.find_section("group");
    if (groups == nullptr) return;
    if (!groups->is_array())
        document.fail("group", groups, "expected [[group]] tables (an array of tables)");
    const auto& entries = groups->as_array();
    for (std::size_t k = 0; k < entries.size(); ++k) {
        SectionReader group(document, "group[" + std::to_string(k + 1) + "]", &entries[k], "group");
        result.groups.emplace_back();
        read_declared_options("group", group, result);
        group.finish();
        const std::string& name = result.groups.back().condition.group;
        if (name.empty()) group.fail("name", "every [[group]] needs a name");
        for (std::size_t other = 0; other + 1 < result.groups.size(); ++other)
            if (result.groups[other].condition.group == name)
                group.fail("name", "group '" + name + "' is defined twice");
    }
}

}  // namespace mesotherm
