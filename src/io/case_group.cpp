#include <set>
#include <string>
#include <vector>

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

void read_one_group(SectionReader& group, Case& result) {
    const int dim = result.system.dimension;
    GroupSpec spec;
    GroupCondition& condition = spec.condition;
    condition.group = group.text("name", "");
    if (group.has("region")) spec.region = read_region(group, dim);
    condition.hold_velocity = group.has("velocity");
    if (condition.hold_velocity) condition.velocity = read_vector(group, "velocity", dim);
    condition.hold_temperature = group.has("temperature");
    condition.temperature = group.real("temperature", 0.0, Range::non_negative());
    if (group.has("force")) condition.force = read_vector(group, "force", dim);
    group.finish();
    if (condition.group.empty()) group.fail("name", "every [[group]] needs a name");
    for (const GroupSpec& other : result.groups)
        if (other.condition.group == condition.group)
            group.fail("name", "group '" + condition.group + "' is defined twice");
    result.groups.push_back(spec);
}

}  // namespace

void read_group_array(const CaseDocument& document, Case& result) {
    const TomlValue* groups = document.find_section("group");
    if (groups == nullptr) return;
    if (!groups->is_array())
        document.fail("group", groups, "expected [[group]] tables (an array of tables)");
    const auto& entries = groups->as_array();
    for (std::size_t k = 0; k < entries.size(); ++k) {
        SectionReader group(document, "group[" + std::to_string(k + 1) + "]", &entries[k]);
        read_one_group(group, result);
    }
}

}  // namespace mesotherm
