// [[material]]: what a body's particles are made of (include/mesotherm/physics/material.hpp,
// docs/materials.md). Every property a material leaves out is the case's own value.
#include <optional>
#include <string>
#include <vector>

#include "io/case_option_builders.hpp"
#include "io/case_sections.hpp"

namespace mesotherm {
namespace {

// The entry being read is the last of Case::materials.
MaterialCaseSpec& current(Case& c) { return c.materials.back(); }

// A number of the material whose default is the case's value (read from an earlier section).
OptionSpec property_option(const std::string& key, double Material::*field, double (*fallback)(const Case&),
                           std::string default_text, Range range, std::string doc, std::string example) {
    return custom_option(
        "material", key, "number", std::move(default_text), doc_range(range), std::move(doc), std::move(example),
        [key, field, fallback, range](SectionReader& material, Case& c) {
            current(c).material.*field = material.real(key, fallback(c), range);
        },
        [field](const Case& c, std::size_t k) -> std::optional<TomlValue> {
            if (k >= c.materials.size()) return std::nullopt;
            return TomlValue(c.materials[k].material.*field);
        });
}

OptionSpec with_first_order_mixing(OptionSpec option) {
    return std::move(option).with_context({"potential.mixing=\"first-order\""});
}

}  // namespace

std::vector<OptionSpec> material_options() {
    OptionSpec name = custom_option(
        "material", "name", "string", "required", "unique", "material name (a [[body]] names it with `material`)",
        "\"steel\"", [](SectionReader& material, Case& c) { current(c).material.name = material.text("name", ""); },
        [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
            if (k >= c.materials.size()) return std::nullopt;
            return TomlValue(c.materials[k].material.name);
        });
    name.takes_text = true;
    std::vector<OptionSpec> options;
    options.push_back(std::move(name));
    options.push_back(with_first_order_mixing(property_option(
        "Tm", &Material::Tm, [](const Case& c) { return c.potential.Tm; }, "`potential.Tm`", Range::positive(),
        "melting temperature of its particles' pair weight alpha(T) (needs potential.mixing = \"first-order\")",
        "0.8")));
    options.push_back(with_first_order_mixing(property_option(
        "width", &Material::width, [](const Case& c) { return c.potential.width; }, "`potential.width`",
        Range::positive(), "smoothing width of its melting step", "0.02")));
    options.push_back(property_option(
        "eta", &Material::eta, [](const Case& c) { return c.model.dissipation.eta; }, "`dissipation.eta`",
        Range::non_negative(), "shear time of its particles' dissipation D_i", "4.0"));
    options.push_back(property_option(
        "zeta", &Material::zeta, [](const Case& c) { return c.model.dissipation.zeta; }, "`dissipation.zeta`",
        Range::non_negative(), "bulk time of its particles' dissipation D_i", "3.0"));
    options.push_back(property_option(
        "capacity", &Material::capacity, [](const Case& c) { return c.model.heat.capacity; }, "`heat.capacity`",
        Range::positive(), "heat capacity of each of its particles", "2.5"));
    options.push_back(property_option(
        "conductivity", &Material::conductivity, [](const Case& c) { return c.model.heat.conductivity; },
        "`heat.conductivity`", Range::non_negative(),
        "conductance of a bond of length r0 between two of its particles; a bond between two materials conducts at "
        "the series mean 2 k_a k_b / (k_a + k_b)",
        "0.7"));
    options.push_back(custom_option(
        "material", "mass", "number", "`system.mass`", "> 0",
        "mass of each particle of a body made of it (a body's own `mass` wins)", "7.8",
        [](SectionReader& material, Case& c) {
            current(c).mass = material.real("mass", c.system.mass, Range::positive());
        },
        [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
            if (k >= c.materials.size()) return std::nullopt;
            return TomlValue(c.materials[k].mass);
        }));
    return options;
}

void read_material_array(const CaseDocument& document, Case& result) {
    const TomlValue* materials = document.find_section("material");
    if (materials == nullptr) return;
    if (!materials->is_array()) document.fail("material", materials, "expected [[material]] tables (an array of tables)");
    const auto& entries = materials->as_array();
    for (std::size_t k = 0; k < entries.size(); ++k) {
        SectionReader material(document, "material[" + std::to_string(k + 1) + "]", &entries[k], "material");
        result.materials.emplace_back();
        read_declared_options("material", material, result);
        material.finish();
        const Material& read = result.materials.back().material;
        if (read.name.empty()) material.fail("name", "every [[material]] needs a name");
        for (std::size_t other = 0; other + 1 < result.materials.size(); ++other)
            if (result.materials[other].material.name == read.name)
                material.fail("name", "material '" + read.name + "' is defined twice");
        const bool own_melting = read.Tm != result.potential.Tm || read.width != result.potential.width;
        if (own_melting && result.potential.mixing != MixingMode::FirstOrder)
            material.fail(material.has("Tm") ? "Tm" : "width",
                          "a melting temperature of its own needs potential.mixing = \"first-order\"");
    }
}

}  // namespace mesotherm
