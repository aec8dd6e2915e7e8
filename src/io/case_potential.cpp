#include "io/case_sections.hpp"

namespace mesotherm {

void read_potential_section(SectionReader& section, Case& result) {
    // Ranges match PotentialParams::validate(), so the message can name the key and line.
    const PotentialParams defaults;
    PotentialParams& params = result.potential;
    params.V0 = section.real("V0", defaults.V0, Range::positive());
    params.r0 = section.real("r0", defaults.r0, Range::positive());
    params.pair = section.choice("pair", "lj", parse_pair_form);
    params.pair_cutoff = section.real("pair_cutoff", defaults.pair_cutoff, Range::above(1.25));
    params.kernel_radius = section.real("kernel_radius", defaults.kernel_radius, Range::above(1.0));
    params.exponents = section.choice("exponents", "calibrated", parse_exponents);
    params.mixing = section.choice("mixing", "constant", parse_mixing_mode);
    params.alpha = section.real("alpha", defaults.alpha, Range::between(0.0, 1.0));
    params.Tc = section.real("Tc", defaults.Tc, Range::positive());
    params.Tm = section.real("Tm", defaults.Tm, Range::non_negative());
    params.width = section.real("width", defaults.width, Range::positive());
    section.finish();
    // The library's own check covers relations between parameters this reader does not know.
    try {
        params.validate();
    } catch (const Error& error) {
        section.fail("", error.what());
    }
}

}  // namespace mesotherm
