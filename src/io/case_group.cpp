#include <array>
#include <cmath>
#include <optional>
#include <type_traits>
#include <set>
#include <string>
#include <vector>

#include "io/case_option_builders.hpp"
#include "io/case_sections.hpp"

namespace mesotherm {
namespace {

// The entry being read is the last of Case::groups.
GroupSpec& current(Case& c) { return c.groups.back(); }

constexpr const char* axis_names[] = {"x", "y", "z"};

// hold_axes (or rigid_axes) = ["x", ...]: distinct names of axes of the system, at least one.
std::array<bool, 3> read_axes(SectionReader& group, const std::string& key, int dim) {
    const std::vector<std::string> names = group.texts(key, {});
    if (names.empty()) group.fail(key, "names no axis (give at least one of \"x\", \"y\"" +
                                           std::string(dim == 3 ? ", \"z\")" : ")"));
    std::array<bool, 3> held{{false, false, false}};
    for (const std::string& name : names) {
        int axis = 0;
        while (axis < dim && name != axis_names[axis]) ++axis;
        if (axis == dim)
            group.fail(key, "unknown axis \"" + name + "\" in " + std::to_string(dim) + "D (known: " +
                                (dim == 3 ? "x, y, z)" : "x, y)"));
        if (held[std::size_t(axis)]) group.fail(key, "axis \"" + name + "\" is named twice");
        held[std::size_t(axis)] = true;
    }
    return held;
}

// One number, or a D-vector given as an array of D numbers, from a TOML value.
double scalar_entry(SectionReader& table, const std::string& key, const TomlValue& value) {
    if (value.is_floating()) return value.as_floating();
    if (value.is_integer()) return static_cast<double>(value.as_integer());
    table.fail(key, "expected numbers");
}

Vec3 vector_entry(SectionReader& table, const std::string& key, const TomlValue& value, int dim) {
    if (!value.is_array() || static_cast<int>(value.as_array().size()) != dim)
        table.fail(key, "each value needs " + std::to_string(dim) + " numbers in " + std::to_string(dim) + "D");
    Vec3 vector = Vec3::Zero();
    for (int axis = 0; axis < dim; ++axis) vector[axis] = scalar_entry(table, key, value.as_array()[axis]);
    return vector;
}

// {t = [t0, t1, ...], values = [...]}: knot times strictly increasing, one value per time
// (a number, or with @p dim > 0 an array of dim numbers).
template <class Value>
PiecewiseLinear<Value> read_schedule(SectionReader& group, const std::string& key, int dim) {
    SectionReader table = group.table(key);
    PiecewiseLinear<Value> schedule;
    schedule.times = table.reals("t", {});
    const TomlValue* values = table.raw("values");
    table.finish();
    if (schedule.times.empty()) table.fail("t", "needs at least one knot time");
    if (values == nullptr || !values->is_array()) table.fail("values", "needs an array with one value per time");
    for (const TomlValue& entry : values->as_array()) {
        if constexpr (std::is_same_v<Value, double>)
            schedule.values.push_back(scalar_entry(table, "values", entry));
        else
            schedule.values.push_back(vector_entry(table, "values", entry, dim));
    }
    if (schedule.values.size() != schedule.times.size())
        table.fail("values", "has " + std::to_string(schedule.values.size()) + " values for " +
                                 std::to_string(schedule.times.size()) + " times");
    for (std::size_t k = 1; k < schedule.times.size(); ++k)
        if (!(schedule.times[k] > schedule.times[k - 1])) table.fail("t", "knot times must strictly increase");
    for (const double time : schedule.times)
        if (time < 0.0) table.fail("t", "knot times must be >= 0 (a run starts at t = 0)");
    return schedule;
}

// {from = start value, time = duration}: linear from `from` at t = 0 to @p end at t = time.
template <class Value>
PiecewiseLinear<Value> read_ramp(SectionReader& group, const std::string& key, const Value& end, int dim) {
    SectionReader table = group.table(key);
    const TomlValue* from = table.raw("from");
    const double duration = table.real("time", 0.0, Range::positive());
    table.finish();
    if (from == nullptr) table.fail("from", "the ramp needs its start value");
    if (!table.has("time")) table.fail("time", "the ramp needs its duration (> 0)");
    Value start{};
    if constexpr (std::is_same_v<Value, double>)
        start = scalar_entry(table, "from", *from);
    else
        start = vector_entry(table, "from", *from, dim);
    return PiecewiseLinear<Value>::ramp(start, end, duration);
}

// A schedule as {t = [...], values = [...]}.
template <class Value>
TomlValue schedule_value(const PiecewiseLinear<Value>& schedule, int dim) {
    TomlValue::table_type table;
    table["t"] = toml_array(schedule.times, schedule.times.size());
    TomlValue::array_type values;
    for (const Value& value : schedule.values) {
        if constexpr (std::is_same_v<Value, double>)
            values.emplace_back(value);
        else
            values.push_back(toml_array(value, static_cast<std::size_t>(dim)));
    }
    table["values"] = TomlValue(values);
    return TomlValue(table);
}

// Two knots from t = 0: written back as a ramp (with the plain key as its end value).
template <class Value>
bool is_ramp(const PiecewiseLinear<Value>& schedule) {
    return schedule.times.size() == 2 && schedule.times[0] == 0.0;
}

// The plain key is written for a constant value or a ramp's end.
template <class Value>
bool writes_plain(const PiecewiseLinear<Value>& schedule) {
    return schedule.empty() || is_ramp(schedule);
}

// Writer of a `*_table` key: any schedule that is not a ramp.
template <class Value>
std::optional<TomlValue> written_table(const PiecewiseLinear<Value>& schedule, int dim) {
    if (writes_plain(schedule)) return std::nullopt;
    return schedule_value(schedule, dim);
}

// Writer of a `*_ramp` key: {from = first value, time = end of the ramp}.
template <class Value>
std::optional<TomlValue> written_ramp(const PiecewiseLinear<Value>& schedule, int dim) {
    if (!is_ramp(schedule)) return std::nullopt;
    TomlValue::table_type table;
    if constexpr (std::is_same_v<Value, double>)
        table["from"] = TomlValue(schedule.values[0]);
    else
        table["from"] = toml_array(schedule.values[0], static_cast<std::size_t>(dim));
    table["time"] = TomlValue(schedule.times[1]);
    return TomlValue(table);
}

// hold_axes needs a held velocity, and a velocity has no entry on a free axis.
void check_held_axes(SectionReader& group, const GroupCondition& condition, int dim) {
    const bool all = condition.hold_axes[0] && condition.hold_axes[1] && condition.hold_axes[2];
    if (all) return;
    if (!condition.hold_velocity) group.fail("hold_axes", "needs `velocity` or `velocity_table` (the held value)");
    const auto free_entry = [&](const Vec3& velocity) {
        for (int axis = 0; axis < dim; ++axis)
            if (!condition.hold_axes[std::size_t(axis)] && velocity[axis] != 0.0) return true;
        return false;
    };
    bool moves_free_axis = free_entry(condition.velocity);
    for (const Vec3& velocity : condition.velocity_schedule.values) moves_free_axis = moves_free_axis || free_entry(velocity);
    if (moves_free_axis)
        group.fail("hold_axes", "the held velocity has a non-zero entry on a free axis (write 0 there)");
}

// rigid_axes needs rigid and names no axis hold_axes holds; a rigid group moves on some axis.
void check_rigid_axes(SectionReader& group, const GroupCondition& condition, int dim) {
    if (group.has("rigid_axes")) {
        if (!condition.rigid) group.fail("rigid_axes", "needs `rigid = true`");
        for (int axis = 0; axis < dim; ++axis)
            if (condition.rigid_axes[std::size_t(axis)] && condition.hold_velocity &&
                condition.hold_axes[std::size_t(axis)])
                group.fail("rigid_axes", std::string("axis \"") + axis_names[axis] +
                                             "\" is held (hold_axes): an axis is held or rigid, not both");
    }
    if (!condition.rigid) return;
    bool moves = false;
    for (int axis = 0; axis < dim; ++axis) moves = moves || condition.rigid_on(axis);
    if (!moves) group.fail("rigid", "the group is held on every axis: nothing is left to move as one body");
}

}  // namespace

Vec3 read_vector(SectionReader& group, const std::string& key, int dim) {
    const std::vector<double> entries = group.reals(key, {});
    if (static_cast<int>(entries.size()) != dim)
        group.fail(key, "needs " + std::to_string(dim) + " entries in " + std::to_string(dim) + "D, got " +
                            std::to_string(entries.size()));
    Vec3 vector = Vec3::Zero();
    for (int axis = 0; axis < dim; ++axis) vector[axis] = entries[axis];
    return vector;
}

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
                      "held velocity: the group moves rigidly at this velocity (a moving wall, or `[0, 0]` to clamp it) on "
                      "the axes of `hold_axes` (all by default)",
                      "[0.5, 0.0]",
                      [](SectionReader& group, Case& c) {
                          GroupCondition& condition = current(c).condition;
                          condition.hold_velocity = group.has("velocity");
                          if (condition.hold_velocity)
                              condition.velocity = read_vector(group, "velocity", c.system.dimension);
                      },
                      [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
                          const GroupCondition& condition = c.groups[k].condition;
                          if (!condition.hold_velocity || !writes_plain(condition.velocity_schedule)) return std::nullopt;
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
                          if (!condition.hold_temperature || !writes_plain(condition.temperature_schedule)) return std::nullopt;
                          return TomlValue(condition.temperature);
                      }),
        custom_option(g, "force", "array of D numbers", "none", "finite",
                      "external force on each free particle of the group", "[0.0, -0.1]",
                      [](SectionReader& group, Case& c) {
                          if (group.has("force")) current(c).condition.force = read_vector(group, "force", c.system.dimension);
                      },
                      [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
                          const GroupCondition& condition = c.groups[k].condition;
                          if (!condition.has_force() || !writes_plain(condition.force_schedule)) return std::nullopt;
                          return vector_value(condition.force, c.system.dimension);
                      }),
        custom_option(g, "hold_axes", "array of strings", "all axes", "distinct names of `\"x\"`, `\"y\"`, `\"z\"` (3D)",
                      "the axes on which `velocity` (or `velocity_table`) is held; the other components move freely "
                      "under the forces (`force` included). Their `velocity` entries must be 0",
                      "[\"x\"]",
                      [](SectionReader& group, Case& c) {
                          if (group.has("hold_axes"))
                              current(c).condition.hold_axes = read_axes(group, "hold_axes", c.system.dimension);
                      },
                      [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
                          const GroupCondition& condition = c.groups[k].condition;
                          if (!condition.hold_velocity) return std::nullopt;
                          TomlValue::array_type names;
                          for (int axis = 0; axis < c.system.dimension; ++axis)
                              if (condition.hold_axes[std::size_t(axis)]) names.emplace_back(axis_names[axis]);
                          if (static_cast<int>(names.size()) == c.system.dimension) return std::nullopt;
                          return TomlValue(names);
                      })
            .with_context({"group.velocity=[0.5, 0.0]"}),
        custom_option(g, "rigid", "boolean", "false", "",
                      "the group moves as one rigid body (translation only) on `rigid_axes`: each member's velocity "
                      "component there changes at (sum of the members' forces, `force` included) / (sum of their "
                      "masses). Members start at the group's mass-weighted mean velocity there. Not with MPI "
                      "(docs/loads.md, \"Rigid groups\")",
                      "true",
                      [](SectionReader& group, Case& c) { current(c).condition.rigid = group.boolean("rigid", false); },
                      [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
                          if (!c.groups[k].condition.rigid) return std::nullopt;
                          return TomlValue(true);
                      }),
        custom_option(g, "rigid_axes", "array of strings", "every axis `hold_axes` does not hold",
                      "distinct names of `\"x\"`, `\"y\"`, `\"z\"` (3D); none held by `hold_axes`",
                      "the axes on which a `rigid` group moves as one body; on the others its members move freely",
                      "[\"y\"]",
                      [](SectionReader& group, Case& c) {
                          GroupCondition& condition = current(c).condition;
                          if (group.has("rigid_axes"))
                              condition.rigid_axes = read_axes(group, "rigid_axes", c.system.dimension);
                      },
                      [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
                          const GroupCondition& condition = c.groups[k].condition;
                          if (!condition.rigid) return std::nullopt;
                          TomlValue::array_type names;
                          bool all_free_axes = true;
                          for (int axis = 0; axis < c.system.dimension; ++axis) {
                              if (condition.rigid_on(axis)) names.emplace_back(axis_names[axis]);
                              const bool held = condition.hold_velocity && condition.hold_axes[std::size_t(axis)];
                              all_free_axes = all_free_axes && (condition.rigid_on(axis) || held);
                          }
                          if (all_free_axes) return std::nullopt;
                          return TomlValue(names);
                      })
            .with_context({"group.rigid=true"}),
        custom_option(g, "velocity_ramp", "table `{from = [...], time = t1}`", "none", "D numbers; time > 0",
                      "the held velocity goes linearly from `from` at t = 0 to `velocity` at t = `time`, then stays",
                      "{from = [0.0, 0.0], time = 2.0}",
                      [](SectionReader& group, Case& c) {
                          GroupCondition& condition = current(c).condition;
                          if (!group.has("velocity_ramp")) return;
                          if (!condition.hold_velocity) group.fail("velocity_ramp", "needs `velocity` (the end value)");
                          condition.velocity_schedule =
                              read_ramp(group, "velocity_ramp", condition.velocity, c.system.dimension);
                      },
                      [](const Case& c, std::size_t k) {
                          return written_ramp(c.groups[k].condition.velocity_schedule, c.system.dimension);
                      })
            .with_context({"group.velocity=[0.5, 0.0]"}),
        custom_option(g, "velocity_table", "table `{t = [...], values = [[...], ...]}`", "none",
                      "t strictly increasing, >= 0; one D-vector per time",
                      "held velocity piecewise-linear in t through the knots (the first value before the first "
                      "time, the last after the last); instead of `velocity`. Two knots from t = 0 are resolved as a ramp",
                      "{t = [0.0, 1.0, 3.0], values = [[0.0, 0.0], [0.5, 0.0], [0.5, 0.0]]}",
                      [](SectionReader& group, Case& c) {
                          GroupCondition& condition = current(c).condition;
                          if (!group.has("velocity_table")) return;
                          if (group.has("velocity")) group.fail("velocity_table", "give `velocity` or `velocity_table`, not both");
                          condition.velocity_schedule = read_schedule<Vec3>(group, "velocity_table", c.system.dimension);
                          condition.hold_velocity = true;
                          condition.velocity = condition.velocity_schedule.values.back();
                      },
                      [](const Case& c, std::size_t k) {
                          return written_table(c.groups[k].condition.velocity_schedule, c.system.dimension);
                      }),
        custom_option(g, "temperature_ramp", "table `{from = T0, time = t1}`", "none", "from >= 0; time > 0",
                      "the reservoir temperature goes linearly from `from` at t = 0 to `temperature` at t = `time`, "
                      "then stays",
                      "{from = 0.1, time = 5.0}",
                      [](SectionReader& group, Case& c) {
                          GroupCondition& condition = current(c).condition;
                          if (!group.has("temperature_ramp")) return;
                          if (!condition.hold_temperature)
                              group.fail("temperature_ramp", "needs `temperature` (the end value)");
                          condition.temperature_schedule = read_ramp(group, "temperature_ramp", condition.temperature, 0);
                          if (condition.temperature_schedule.values.front() < 0.0)
                              group.fail("temperature_ramp", "from must be >= 0");
                      },
                      [](const Case& c, std::size_t k) { return written_ramp(c.groups[k].condition.temperature_schedule, 0); })
            .with_context({"group.temperature=0.3"}),
        custom_option(g, "temperature_table", "table `{t = [...], values = [...]}`", "none",
                      "t strictly increasing, >= 0; values >= 0",
                      "reservoir temperature piecewise-linear in t through the knots; instead of `temperature`",
                      "{t = [0.0, 5.0, 10.0], values = [0.1, 0.5, 0.5]}",
                      [](SectionReader& group, Case& c) {
                          GroupCondition& condition = current(c).condition;
                          if (!group.has("temperature_table")) return;
                          if (group.has("temperature"))
                              group.fail("temperature_table", "give `temperature` or `temperature_table`, not both");
                          condition.temperature_schedule = read_schedule<double>(group, "temperature_table", 0);
                          for (const double T : condition.temperature_schedule.values)
                              if (T < 0.0) group.fail("temperature_table", "every value must be >= 0");
                          condition.hold_temperature = true;
                          condition.temperature = condition.temperature_schedule.values.back();
                      },
                      [](const Case& c, std::size_t k) { return written_table(c.groups[k].condition.temperature_schedule, 0); }),
        custom_option(g, "force_ramp", "table `{from = [...], time = t1}`", "none", "D numbers; time > 0",
                      "the force goes linearly from `from` at t = 0 to `force` at t = `time`, then stays",
                      "{from = [0.0, 0.0], time = 2.0}",
                      [](SectionReader& group, Case& c) {
                          GroupCondition& condition = current(c).condition;
                          if (!group.has("force_ramp")) return;
                          if (!group.has("force")) group.fail("force_ramp", "needs `force` (the end value)");
                          condition.force_schedule = read_ramp(group, "force_ramp", condition.force, c.system.dimension);
                      },
                      [](const Case& c, std::size_t k) {
                          return written_ramp(c.groups[k].condition.force_schedule, c.system.dimension);
                      })
            .with_context({"group.force=[0.0, -0.1]"}),
        custom_option(g, "force_table", "table `{t = [...], values = [[...], ...]}`", "none",
                      "t strictly increasing, >= 0; one D-vector per time",
                      "external force per free particle, piecewise-linear in t through the knots; instead of `force`",
                      "{t = [1.0, 5.0], values = [[0.0, 0.0], [0.0, -0.2]]}",
                      [](SectionReader& group, Case& c) {
                          GroupCondition& condition = current(c).condition;
                          if (!group.has("force_table")) return;
                          if (group.has("force")) group.fail("force_table", "give `force` or `force_table`, not both");
                          condition.force_schedule = read_schedule<Vec3>(group, "force_table", c.system.dimension);
                          condition.force = condition.force_schedule.values.back();
                      },
                      [](const Case& c, std::size_t k) {
                          return written_table(c.groups[k].condition.force_schedule, c.system.dimension);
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
        check_held_axes(group, result.groups.back().condition, result.system.dimension);
        check_rigid_axes(group, result.groups.back().condition, result.system.dimension);
        const std::string& name = result.groups.back().condition.group;
        if (name.empty()) group.fail("name", "every [[group]] needs a name");
        for (std::size_t other = 0; other + 1 < result.groups.size(); ++other)
            if (result.groups[other].condition.group == name)
                group.fail("name", "group '" + name + "' is defined twice");
    }
}

}  // namespace mesotherm
