// [[wall]]: smooth walls, a plane or a shape's surface (include/mesotherm/physics/wall_params.hpp,
// docs/loads.md).
#include <optional>
#include <string>
#include <vector>

#include "io/case_option_builders.hpp"
#include "io/case_sections.hpp"
#include "io/case_shape.hpp"

namespace mesotherm {
namespace {

// The entry being read is the last of Case::model.walls.
WallParams& current(Case& c) { return c.model.walls.back(); }

// A plane wall's key (point, normal): a shape wall has neither.
void refuse_with_a_shape(SectionReader& wall, const std::string& key) {
    if (wall.has(key) && wall.has("shape"))
        wall.fail(key, "a wall on a shape has no " + key + " (it is the shape's surface)");
}

// A vector key of the wall: read when given.
// With @p plane_only, a plane wall's: refused next to a shape, not written for a shape wall.
OptionSpec vector_option(const std::string& key, Vec3 WallParams::*field, std::string default_text, std::string doc,
                         std::string example, bool plane_only) {
    return custom_option(
        "wall", key, "array of D numbers", std::move(default_text), plane_only ? "finite; not with `shape`" : "finite",
        std::move(doc), std::move(example),
        [key, field, plane_only](SectionReader& wall, Case& c) {
            if (plane_only) refuse_with_a_shape(wall, key);
            if (wall.has(key)) current(c).*field = read_vector(wall, key, c.system.dimension);
        },
        [field, plane_only](const Case& c, std::size_t k) -> std::optional<TomlValue> {
            if (k >= c.model.walls.size() || (plane_only && c.model.walls[k].shape)) return std::nullopt;
            return toml_array(c.model.walls[k].*field, static_cast<std::size_t>(c.system.dimension));
        });
}

// A positive number of the wall.
OptionSpec positive_option(const std::string& key, double WallParams::*field, std::string doc, std::string example) {
    return custom_option(
        "wall", key, "number", doc_number(WallParams{}.*field), "> 0", std::move(doc), std::move(example),
        [key, field](SectionReader& wall, Case& c) {
            current(c).*field = wall.real(key, WallParams{}.*field, Range::positive());
        },
        [field](const Case& c, std::size_t k) -> std::optional<TomlValue> {
            if (k >= c.model.walls.size()) return std::nullopt;
            return TomlValue(c.model.walls[k].*field);
        });
}

}  // namespace

// Every wall option's example needs a free axis across the wall (y; periodic by default).
OptionSpec with_free_y(OptionSpec option) {
    return std::move(option).with_context({"system.boundary=[\"periodic\", \"free\"]"});
}

std::vector<OptionSpec> wall_options() {
    OptionSpec normal = custom_option(
        "wall", "normal", "array of D numbers", "required without `shape`",
        "finite, not zero; across the free axes only; not with `shape`",
        "the side of the plane the particles are on (normalised)", "[0.0, -1.0]",
        [](SectionReader& wall, Case& c) {
            refuse_with_a_shape(wall, "normal");
            if (wall.has("shape")) return;
            if (!wall.has("normal")) wall.fail("normal", "every [[wall]] needs a normal (a plane) or a shape");
            const Vec3 n = read_vector(wall, "normal", c.system.dimension);
            if (n.isZero(0.0)) wall.fail("normal", "must not be zero");
            current(c).normal = n;
        },
        [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
            if (k >= c.model.walls.size() || c.model.walls[k].shape) return std::nullopt;
            return toml_array(c.model.walls[k].normal, static_cast<std::size_t>(c.system.dimension));
        });
    OptionSpec potential = custom_option(
        "wall", "potential", "string", "`\"lj93\"`", doc_choices({"lj93", "harmonic"}),
        "U(h) of the distance h from the plane or the shape's surface: lj93 eps [(2/15)(sigma/h)^9 - "
        "(sigma/h)^3] shifted to 0 at the "
        "cutoff, harmonic eps (h - cutoff)^2 (LAMMPS fix wall/lj93, wall/harmonic)",
        "\"harmonic\"",
        [](SectionReader& wall, Case& c) { current(c).potential = wall.choice("potential", "lj93", parse_wall_potential); },
        [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
            if (k >= c.model.walls.size()) return std::nullopt;
            return TomlValue(to_string(c.model.walls[k].potential));
        });
    potential.takes_text = true;
    OptionSpec shape = custom_option(
        "wall", "shape", "table `{kind = ..., ...}`", "none (a plane)", shape_table_rule() + "; as `body.shape`",
        "the wall is this shape's surface (LAMMPS fix wall/region): h is the distance from its nearest point, "
        "on `side` (docs/loads.md)",
        "{kind = \"disc\", center = [5.0, 4.0], radius = 2.0}",
        [](SectionReader& wall, Case& c) {
            if (!wall.has("shape")) return;
            SectionReader table = wall.table("shape");
            current(c).shape = read_shape(table, c.system.dimension);
        },
        [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
            if (k >= c.model.walls.size() || !c.model.walls[k].shape) return std::nullopt;
            return shape_value(*c.model.walls[k].shape);
        });
    OptionSpec side = custom_option(
        "wall", "side", "string", "`\"inside\"`", doc_choices({"inside", "outside"}) + "; only with `shape`",
        "where a shape wall keeps the particles: inside the shape (a container, a die channel) or outside it (an "
        "indenter, a die block)",
        "\"outside\"",
        [](SectionReader& wall, Case& c) {
            if (wall.has("side") && !wall.has("shape")) wall.fail("side", "only a wall on a shape has a side");
            current(c).side = wall.choice("side", "inside", parse_wall_side);
        },
        [](const Case& c, std::size_t k) -> std::optional<TomlValue> {
            if (k >= c.model.walls.size() || !c.model.walls[k].shape) return std::nullopt;
            return TomlValue(to_string(c.model.walls[k].side));
        });
    side.takes_text = true;
    std::vector<OptionSpec> options;
    options.push_back(vector_option("point", &WallParams::point, "the origin", "a point of the plane at t = 0",
                                    "[0.0, -4.0]", true));
    options.push_back(std::move(normal));
    options.push_back(std::move(shape));
    options.push_back(std::move(side).with_context(
        {"wall.shape={kind = \"disc\", center = [5.0, 4.0], radius = 2.0}"}));
    options.push_back(vector_option("velocity", &WallParams::velocity, "at rest",
                                    "the plane or shape moves: it is translated by velocity t (its work on the "
                                    "particles is external work)",
                                    "[0.0, 0.01]", false));
    options.push_back(std::move(potential));
    options.push_back(positive_option("strength", &WallParams::strength, "eps, the energy scale of U", "2.0"));
    options.push_back(
        positive_option("sigma", &WallParams::sigma, "sigma of lj93 (its minimum lies at (2/5)^(1/6) sigma)", "0.8"));
    options.push_back(positive_option("cutoff", &WallParams::cutoff,
                                      "the wall acts on particles closer than this to the plane or the shape's surface",
                                      "1.5"));
    for (OptionSpec& option : options) {
        std::vector<std::string> context = option.example_context;
        option = with_free_y(std::move(option));
        option.example_context.insert(option.example_context.end(), context.begin(), context.end());
    }
    return options;
}

void read_wall_array(const CaseDocument& document, Case& result) {
    const TomlValue* walls = document.find_section("wall");
    if (walls == nullptr) return;
    if (!walls->is_array()) document.fail("wall", walls, "expected [[wall]] tables (an array of tables)");
    const auto& entries = walls->as_array();
    for (std::size_t k = 0; k < entries.size(); ++k) {
        SectionReader wall(document, "wall[" + std::to_string(k + 1) + "]", &entries[k], "wall");
        result.model.walls.emplace_back();
        read_declared_options("wall", wall, result);
        wall.finish();
        // (An initial_state file's box is checked when the model is built.)
        // (A shape wall is checked against the box by check_shape_walls, case_file.cpp.)
        const bool lattice = result.system.initial_state.empty() && !result.model.walls.back().shape;
        for (int axis = 0; lattice && axis < result.system.dimension; ++axis)
            if (result.system.lattice.boundary[std::size_t(axis)] == Boundary::Periodic &&
                result.model.walls.back().normal[axis] != 0.0)
                wall.fail("normal", "has a component along periodic axis " + std::to_string(axis) +
                                        " (set system.boundary free there)");
    }
}

}  // namespace mesotherm
