#include "io/case_option_builders.hpp"
#include "io/case_sections.hpp"

namespace mesotherm {

std::vector<OptionSpec> dissipation_options() {
    const std::string d = "dissipation";
    return {
        // A [dissipation] section switches dissipation on unless it says enabled = false.
        custom_option(
            d, "enabled", "boolean", "true when the section is present", "",
            "false keeps the section but switches dissipation off", "true",
            [](SectionReader& section, Case& c) {
                c.model.dissipation_enabled =
                    section.boolean("enabled", c.model.dissipation_enabled || section.present());
            },
            [](const Case& c, std::size_t) { return std::optional<TomlValue>(TomlValue(c.model.dissipation_enabled)); }),
        real_option(d, "eta", MESOTHERM_CASE_FIELD(model.dissipation.eta), Range::non_negative(), "shear time", "0.5"),
        real_option(d, "zeta", MESOTHERM_CASE_FIELD(model.dissipation.zeta), Range::non_negative(), "bulk time",
                    "0.25"),
        real_option(d, "radius", MESOTHERM_CASE_FIELD(model.dissipation.radius), Range::above(1.0),
                    "support of the least-squares weight of the velocity gradient", "2.5")
            .with_range("> 1 (units of r0), and beyond `system.spacing`"),
        choice_option(d, "weight", MESOTHERM_CASE_FIELD(model.dissipation.weight),
                      dissipation_weight_names, parse_dissipation_weight,
                      "dissipation weight w_i (`\"potential-share\"` is `\"potential\"`): the particle's share of "
                      "the potential energy, or V0",
                      "\"unit\""),
        real_option(d, "isotropy_floor", MESOTHERM_CASE_FIELD(model.dissipation.isotropy_floor),
                    {0.0, 1.0, true, true},
                    "below this isotropy det A / (tr A / D)^D of its neighbourhood a particle's velocity gradient "
                    "is not resolved and it does not dissipate",
                    "0.002"),
        real_option(d, "isotropy_full", MESOTHERM_CASE_FIELD(model.dissipation.isotropy_full),
                    {0.0, 1.0, true, false},
                    "above this isotropy a particle dissipates fully (a C2 step from `isotropy_floor`)", "0.05")
            .with_range("(isotropy_floor, 1]"),
    };
}

std::vector<OptionSpec> heat_options() {
    const std::string h = "heat";
    return {
        real_option(h, "capacity", MESOTHERM_CASE_FIELD(model.heat.capacity), Range::positive(),
                    "heat capacity c of every particle", "2.0"),
        real_option(h, "conductivity", MESOTHERM_CASE_FIELD(model.heat.conductivity), Range::non_negative(),
                    "conductance of a bond of length r0; 0 switches conduction off", "0.5"),
        real_option(h, "radius", MESOTHERM_CASE_FIELD(model.heat.radius), Range::above(1.0),
                    "support of the conduction kernel", "1.8")
            .with_range("> 1 (units of r0), and beyond `system.spacing` when conducting"),
        choice_option(h, "heating", MESOTHERM_CASE_FIELD(model.heat.heating),
                      heating_mode_names, parse_heating_mode,
                      "who receives the dissipated heat: q_i = 2 D_i, or the paper's v_i . dD/dv_i", "\"paper\""),
        choice_option(h, "closure", MESOTHERM_CASE_FIELD(model.heat.closure),
                      heat_closure_names, parse_heat_closure,
                      "c dT/dt = q + Q, or (c + dE/dT) dT/dt = q + Q (conserves H with a T-dependent potential)",
                      "\"consistent\""),
    };
}

void read_dissipation_section(SectionReader& section, Case& result) {
    read_declared_options("dissipation", section, result);
    section.finish();
    try {
        result.model.dissipation.validate();
    } catch (const Error& error) {
        section.fail("", error.what());
    }
}

void read_heat_section(SectionReader& section, Case& result) {
    read_declared_options("heat", section, result);
    section.finish();
    try {
        result.model.heat.validate();
    } catch (const Error& error) {
        section.fail("", error.what());
    }
}

}  // namespace mesotherm
