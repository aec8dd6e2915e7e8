// `[[body]]` entries: a shape (an inline table, nested for union and difference) filled with
// a lattice of its own, with its own mass, temperature and velocities.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "io/case_option_builders.hpp"
#include "io/case_sections.hpp"
#include "io/case_shape.hpp"

namespace mesotherm {
namespace {

// The entry being read is the last of Case::bodies.
BodySpec& current(Case& c) { return c.bodies.back().body; }

const BodySpec* body_at(const Case& c, std::size_t k) { return k < c.bodies.size() ? &c.bodies[k].body : nullptr; }

// A value of the body being written, or nothing when @p k names no body.
template <class Make>
auto of_body(Make make) {
    return [make](const Case& c, std::size_t k) -> std::optional<TomlValue> {
        const BodySpec* body = body_at(c, k);
        if (body == nullptr) return std::nullopt;
        return make(c, *body);
    };
}

// The body's lattice kind, which must be of the system's dimension.
void read_lattice(SectionReader& body, Case& c) {
    const int dim = c.system.dimension;
    BodySpec& spec = current(c);
    spec.lattice = body.choice("lattice", to_string(reference_lattice(dim)), parse_lattice_kind);
    if (lattice_dimension(spec.lattice) != dim)
        body.fail("lattice", "lattice '" + to_string(spec.lattice) + "' is " +
                                 std::to_string(lattice_dimension(spec.lattice)) + "-dimensional but system.dimension = " +
                                 std::to_string(dim));
}

// Below 0.5 r0 the initial state's overlap check would reject what the rule kept; at or
// above the spacing the body would drop its own neighbours.
void read_clearance(SectionReader& body, Case& c) {
    BodySpec& spec = current(c);
    spec.clearance = body.real("clearance", 0.9 * spec.spacing, Range::positive());
    if (spec.clearance < 0.5 * c.potential.r0)
        body.fail("clearance", "must be >= 0.5 potential.r0 (the overlap check of the initial state), got " +
                                   doc_number(spec.clearance));
    if (spec.clearance >= spec.spacing)
        body.fail("clearance", "must be below the body's spacing " + doc_number(spec.spacing) +
                                   " (or it drops its own neighbours), got " + doc_number(spec.clearance));
}

const MaterialCaseSpec* material_of(const Case& c, const BodyCaseSpec& body) {
    for (const MaterialCaseSpec& material : c.materials)
        if (material.material.name == body.material) return &material;
    return nullptr;
}

void read_material(SectionReader& body, Case& c) {
    if (!body.has("material")) return;
    const std::string name = body.text("material", "");
    c.bodies.back().material = name;
    if (material_of(c, c.bodies.back()) == nullptr) body.fail("material", "no [[material]] is named '" + name + "'");
}

// Each material some body is made of gives its particles, the group of its name, that material.
void assign_materials(Case& c) {
    for (const MaterialCaseSpec& material : c.materials) {
        const bool used = std::any_of(c.bodies.begin(), c.bodies.end(),
                                      [&](const BodyCaseSpec& body) { return body.material == material.material.name; });
        if (used) c.model.materials.push_back({material.material.name, material.material});
    }
}

void read_thermal(SectionReader& body, Case& c) {
    c.bodies.back().thermal_velocity = read_thermal_velocity_table(body);
}

}  // namespace

std::vector<OptionSpec> body_options() {
    const std::string b = "body";
    OptionSpec name = custom_option(
        b, "name", "string", "required", "unique", "body name (a [[group]] may name it with `body`)", "\"billet\"",
        [](SectionReader& body, Case& c) { current(c).name = body.text("name", ""); },
        of_body([](const Case&, const BodySpec& body) { return TomlValue(body.name); }));
    name.takes_text = true;
    OptionSpec lattice = custom_option(
        b, "lattice", "string", "`\"hex\"` in 2D, `\"fcc\"` in 3D", "as `system.lattice`, of the system's dimension",
        "crystal the body is filled with", "\"square\"", read_lattice,
        of_body([](const Case&, const BodySpec& body) { return TomlValue(to_string(body.lattice)); }));
    lattice.takes_text = true;
    return {
        std::move(name),
        custom_option(b, "shape", "table `{kind = ..., ...}`", "required",
                      shape_table_rule(),
                      "the solid the body fills (docs/bodies.md); its lattice sites inside it and inside the "
                      "box become particles. Must hold at least one site of the box",
                      "{kind = \"disc\", center = [4.0, 5.0], radius = 3.0}",
                      [](SectionReader& body, Case& c) {
                          if (!body.has("shape")) body.fail("shape", "every [[body]] needs a shape");
                          SectionReader table = body.table("shape");
                          current(c).shape = read_shape(table, c.system.dimension);
                      },
                      of_body([](const Case&, const BodySpec& body) { return shape_value(body.shape); })),
        std::move(lattice),
        custom_option(b, "spacing", "number", "`potential.r0`", "> 0", "nearest-neighbour distance of its lattice",
                      "1.1",
                      [](SectionReader& body, Case& c) {
                          current(c).spacing = body.real("spacing", c.potential.r0, Range::positive());
                      },
                      of_body([](const Case&, const BodySpec& body) { return TomlValue(body.spacing); })),
        custom_option(b, "orientation", "number (degrees)", "0", "finite",
                      "rotation of its lattice, counter-clockwise (3D: about `orientation_axis`)", "30.0",
                      [](SectionReader& body, Case& c) { current(c).orientation = body.real("orientation", 0.0); },
                      of_body([](const Case&, const BodySpec& body) { return TomlValue(body.orientation); })),
        custom_option(b, "orientation_axis", "array of 3 numbers", "[0, 0, 1]", "non-zero; 3D only",
                      "axis the lattice is rotated about", "[1.0, 0.0, 0.0]",
                      [](SectionReader& body, Case& c) {
                          if (body.has("orientation_axis") && c.system.dimension != 3)
                              body.fail("orientation_axis", "only in 3D (a 2D lattice turns about z)");
                          const Vec3 axis = read_point(body, "orientation_axis", 3, Vec3::UnitZ());
                          if (axis.norm() == 0.0) body.fail("orientation_axis", "must be a non-zero vector");
                          current(c).orientation_axis = axis;
                      },
                      [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
                          const BodySpec* body = body_at(c, k);
                          if (body == nullptr || c.system.dimension != 3) return std::nullopt;
                          return vector_value(body->orientation_axis, 3);
                      })
            .with_context({"system.dimension=3", "body.shape={kind = \"sphere\", center = [2.0, 2.0, 2.0], radius = 2.0}"}),
        custom_option(b, "offset", "array of D numbers", "the origin", "finite",
                      "where its lattice's origin site sits (shifts the lattice inside the shape)", "[0.25, 0.5]",
                      [](SectionReader& body, Case& c) {
                          current(c).offset = read_point(body, "offset", c.system.dimension, Vec3::Zero());
                      },
                      of_body([](const Case& c, const BodySpec& body) {
                          return vector_value(body.offset, c.system.dimension);
                      })),
        custom_option(b, "material", "string", "none: the default material", "the name of a [[material]]",
                      "what its particles are made of: their melting, dissipation, heat and mass (docs/materials.md)",
                      "\"steel\"", read_material,
                      [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
                          if (k >= c.bodies.size() || c.bodies[k].material.empty()) return std::nullopt;
                          return TomlValue(c.bodies[k].material);
                      })
            .with_context({"material.name=\"steel\"", "body.name=\"b\"", "system.box={lo = [0.0, 0.0], hi = [12.0, 10.0]}"}),
        custom_option(b, "mass", "number", "its material's `mass`, else `system.mass`", "> 0",
                      "mass of each of its particles", "3.0",
                      [](SectionReader& body, Case& c) {
                          const MaterialCaseSpec* material = material_of(c, c.bodies.back());
                          current(c).mass =
                              body.real("mass", material ? material->mass : c.system.mass, Range::positive());
                      },
                      of_body([](const Case&, const BodySpec& body) { return TomlValue(body.mass); })),
        custom_option(b, "temperature", "number", "`system.temperature`", ">= 0",
                      "initial temperature of its particles", "0.45",
                      [](SectionReader& body, Case& c) {
                          current(c).temperature =
                              body.real("temperature", c.system.temperature, Range::non_negative());
                      },
                      of_body([](const Case&, const BodySpec& body) { return TomlValue(body.temperature); })),
        custom_option(b, "velocity", "array of D numbers", "at rest", "finite",
                      "initial velocity of its particles (thermal velocities are added to it)", "[0.1, 0.0]",
                      [](SectionReader& body, Case& c) {
                          current(c).velocity = read_point(body, "velocity", c.system.dimension, Vec3::Zero());
                      },
                      of_body([](const Case& c, const BodySpec& body) {
                          return vector_value(body.velocity, c.system.dimension);
                      })),
        custom_option(b, "thermal_velocity", "table `{temperature = T}` or `{speed = u}`, plus `seed`", "none",
                      "as `system.thermal_velocity`",
                      "random velocities of its own particles as `system.thermal_velocity` (momentum-free "
                      "within the body), added to `velocity`",
                      "{temperature = 0.1, seed = 3}", read_thermal,
                      [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
                          if (k >= c.bodies.size()) return std::nullopt;
                          return thermal_velocity_toml(c.bodies[k].thermal_velocity);
                      }),
        custom_option(b, "clearance", "number", "0.9 `spacing`", ">= 0.5 `potential.r0`, below `spacing`",
                      "a site closer than this to a particle placed before it (lattice block, initial_state, "
                      "an earlier body, its own earlier sites) is dropped",
                      "0.8", read_clearance,
                      of_body([](const Case&, const BodySpec& body) { return TomlValue(body.clearance); })),
    };
}

void read_body_array(const CaseDocument& document, Case& result) {
    const TomlValue* bodies = document.find_section("body");
    if (bodies == nullptr) return;
    if (!bodies->is_array()) document.fail("body", bodies, "expected [[body]] tables (an array of tables)");
    const auto& entries = bodies->as_array();
    for (std::size_t k = 0; k < entries.size(); ++k) {
        SectionReader body(document, "body[" + std::to_string(k + 1) + "]", &entries[k], "body");
        result.bodies.emplace_back();
        read_declared_options("body", body, result);
        body.finish();
        const std::string& name = result.bodies.back().body.name;
        if (name.empty()) body.fail("name", "every [[body]] needs a name");
        for (std::size_t other = 0; other + 1 < result.bodies.size(); ++other)
            if (result.bodies[other].body.name == name) body.fail("name", "body '" + name + "' is defined twice");
    }
    assign_materials(result);
}

}  // namespace mesotherm
