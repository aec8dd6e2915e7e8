#include "io/case_sections.hpp"

namespace mesotherm {

void read_dissipation_section(SectionReader& section, Case& result) {
    const DissipationParams defaults;
    DissipationParams& params = result.model.dissipation;
    // A [dissipation] section switches dissipation on unless it says enabled = false.
    result.model.dissipation_enabled =
        section.boolean("enabled", result.model.dissipation_enabled || section.present());
    params.eta = section.real("eta", defaults.eta, Range::non_negative());
    params.zeta = section.real("zeta", defaults.zeta, Range::non_negative());
    params.radius = section.real("radius", defaults.radius, Range::above(1.0));
    params.weight = section.choice("weight", to_string(defaults.weight), parse_dissipation_weight);
    section.finish();
    try {
        params.validate();
    } catch (const Error& error) {
        section.fail("", error.what());
    }
}

void read_heat_section(SectionReader& section, Case& result) {
    const HeatParams defaults;
    HeatParams& params = result.model.heat;
    params.capacity = section.real("capacity", defaults.capacity, Range::positive());
    params.conductivity = section.real("conductivity", defaults.conductivity, Range::non_negative());
    params.radius = section.real("radius", defaults.radius, Range::above(1.0));
    params.heating = section.choice("heating", to_string(defaults.heating), parse_heating_mode);
    params.closure = section.choice("closure", to_string(defaults.closure), parse_heat_closure);
    section.finish();
    try {
        params.validate();
    } catch (const Error& error) {
        section.fail("", error.what());
    }
}

}  // namespace mesotherm
