#include "io/case_option_builders.hpp"
#include "io/case_sections.hpp"

namespace mesotherm {

std::vector<OptionSpec> potential_options() {
    // Ranges match PotentialParams::validate(), so the message can name the key and line.
    const std::string p = "potential";
    return {
        real_option(p, "V0", MESOTHERM_CASE_FIELD(potential.V0), Range::positive(), "well depth of the pair potential",
                    "2.0"),
        real_option(p, "r0", MESOTHERM_CASE_FIELD(potential.r0), Range::positive(),
                    "pair equilibrium distance at T = 0", "1.1"),
        choice_option(p, "pair", MESOTHERM_CASE_FIELD(potential.pair),
                      pair_form_names, parse_pair_form,
                      "pair form (`\"lennard-jones\"` is `\"lj\"`): eq. (2) V0[(r0/r)^12 - 2(r0/r)^6], or eq. (1) "
                      "with the attraction scaled by s(T) = sqrt(1 - (T/Tc)^2)",
                      "\"ostermeyer\""),
        real_option(p, "pair_cutoff", MESOTHERM_CASE_FIELD(potential.pair_cutoff), Range::above(1.25),
                    "pair range; a C2 switch acts on its last 20 %, which must start beyond the minimum. The default "
                    "keeps nearest neighbours only (hex, fcc), the one range where the liquid's bulk modulus equals "
                    "the solid's",
                    "1.6")
            .with_range("> 1.25 (units of r0)"),
        real_option(p, "kernel_radius", MESOTHERM_CASE_FIELD(potential.kernel_radius), Range::above(1.0),
                    "support R0 of the density kernel of the many-body term; must reach the nearest neighbours",
                    "2.5")
            .with_range("> 1 (units of r0)"),
        choice_option(p, "exponents", MESOTHERM_CASE_FIELD(potential.exponents),
                      exponents_names, parse_exponents,
                      "exponents (a, b) of V*(n) = (Z/2) V0 [(n/n0)^a - 2 (n/n0)^b]: (12/p, 6/p) with p measured "
                      "from the kernel on the reference lattice, or the paper's (12/D, 6/D)",
                      "\"paper\""),
        choice_option(p, "mixing", MESOTHERM_CASE_FIELD(potential.mixing),
                      mixing_mode_names, parse_mixing_mode,
                      "how the pair weight alpha(T) depends on T (beta = 1 - alpha weights the many-body term)",
                      "\"first-order\""),
        real_option(p, "alpha", MESOTHERM_CASE_FIELD(potential.alpha), Range::between(0.0, 1.0),
                    "the pair weight when `mixing = \"constant\"`", "0.5"),
        real_option(p, "Tc", MESOTHERM_CASE_FIELD(potential.Tc), Range::positive(),
                    "critical temperature: `linear` mixing uses alpha = clamp(1 - T/Tc, 0, 1); the `ostermeyer` "
                    "pair uses it in s(T)",
                    "1.5"),
        real_option(p, "Tm", MESOTHERM_CASE_FIELD(potential.Tm), Range::non_negative(),
                    "melting temperature where `first-order` mixing drops alpha from 1 to 0", "0.4"),
        real_option(p, "width", MESOTHERM_CASE_FIELD(potential.width), Range::positive(),
                    "temperature width over which the `first-order` step is smoothed", "0.1"),
    };
}

void read_potential_section(SectionReader& section, Case& result) {
    read_declared_options("potential", section, result);
    section.finish();
    // The library's own check covers relations between parameters this reader does not know.
    try {
        result.potential.validate();
    } catch (const Error& error) {
        section.fail("", error.what());
    }
}

}  // namespace mesotherm
