// Shape tables of the case file, shared by `[[body]]` and `[[wall]]` (io/case_shape.hpp).
#include "io/case_shape.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "io/case_sections.hpp"

namespace mesotherm {
namespace {

std::string entries_word(int dim) { return std::to_string(dim) + " entries in " + std::to_string(dim) + "D"; }

}  // namespace

Vec3 read_point(SectionReader& table, const std::string& key, int dim, const Vec3& fallback) {
    if (!table.has(key)) return fallback;
    const std::vector<double> entries = table.reals(key, {});
    if (static_cast<int>(entries.size()) != dim)
        table.fail(key, "needs " + entries_word(dim) + ", got " + std::to_string(entries.size()));
    Vec3 point = Vec3::Zero();
    for (int axis = 0; axis < dim; ++axis) point[axis] = entries[axis];
    return point;
}

namespace {

Vec3 required_point(SectionReader& table, const std::string& key, int dim) {
    if (!table.has(key)) table.fail(key, "is required");
    return read_point(table, key, dim, Vec3::Zero());
}

double required_positive(SectionReader& table, const std::string& key) {
    if (!table.has(key)) table.fail(key, "is required");
    return table.real(key, 0.0, Range::positive());
}

// The vertices of a polygon: an array of [x, y] pairs.
std::vector<Vec3> read_vertices(SectionReader& table) {
    const TomlValue* given = table.raw("vertices");
    if (given == nullptr) table.fail("vertices", "is required");
    if (!given->is_array()) table.fail("vertices", "expected an array of [x, y] pairs");
    std::vector<Vec3> vertices;
    for (const TomlValue& vertex : given->as_array()) {
        const bool pair = vertex.is_array() && vertex.as_array().size() == 2;
        if (pair)
            for (const TomlValue& x : vertex.as_array()) {
                if (!(x.is_floating() || x.is_integer())) table.fail("vertices", "expected an array of [x, y] pairs");
                if (x.is_floating() && !std::isfinite(x.as_floating()))
                    table.fail("vertices", "every coordinate must be finite");
            }
        if (!pair) table.fail("vertices", "expected an array of [x, y] pairs");
        const auto number = [](const TomlValue& x) { return x.is_integer() ? double(x.as_integer()) : x.as_floating(); };
        vertices.emplace_back(number(vertex.as_array()[0]), number(vertex.as_array()[1]), 0.0);
    }
    if (vertices.size() < 3)
        table.fail("vertices", "a polygon needs at least 3 vertices, got " + std::to_string(vertices.size()));
    return vertices;
}


// The shapes of a union or difference: `of = [{...}, {...}]`.
std::vector<Shape> read_parts(SectionReader& table, int dim) {
    const TomlValue* given = table.raw("of");
    if (given == nullptr) table.fail("of", "is required: the shapes to combine");
    if (!given->is_array()) table.fail("of", "expected an array of shape tables");
    std::vector<Shape> parts;
    const auto& entries = given->as_array();
    for (std::size_t k = 0; k < entries.size(); ++k) {
        if (!entries[k].is_table()) table.fail("of", "expected an array of shape tables");
        SectionReader part(table.document(), table.section() + ".of[" + std::to_string(k + 1) + "]", &entries[k]);
        parts.push_back(read_shape(part, dim));
    }
    return parts;
}

// Reads the keys of @p kind, then builds the shape; a problem the constructor finds (lo not
// below hi, a zero normal) is reported at @p key.
Shape shape_of_kind(SectionReader& table, ShapeKind kind, int dim) {
    const auto build = [&table](const char* key, auto make) -> Shape {
        try {
            return make();
        } catch (const Error& error) {
            table.fail(key, error.what());
        }
    };
    switch (kind) {
    case ShapeKind::Box: {
        const Vec3 lo = required_point(table, "lo", dim), hi = required_point(table, "hi", dim);
        return build("hi", [&] { return Shape::box(dim, lo, hi); });
    }
    case ShapeKind::Ball: {
        const Vec3 center = required_point(table, "center", dim);
        const double radius = required_positive(table, "radius");
        return build("radius", [&] { return Shape::ball(dim, center, radius); });
    }
    case ShapeKind::Cylinder: {
        const Vec3 center = required_point(table, "center", dim);
        const Vec3 axis = required_point(table, "axis", dim);
        const double radius = required_positive(table, "radius");
        const double length = table.real("length", 0.0, Range::positive());
        return build("axis", [&] { return Shape::cylinder(center, axis, radius, length); });
    }
    case ShapeKind::HalfSpace: {
        const Vec3 point = required_point(table, "point", dim), normal = required_point(table, "normal", dim);
        return build("normal", [&] { return Shape::half_space(dim, point, normal); });
    }
    case ShapeKind::Polygon: {
        std::vector<Vec3> vertices = read_vertices(table);
        return build("vertices", [&] { return Shape::polygon(std::move(vertices)); });
    }
    case ShapeKind::Union: {
        std::vector<Shape> parts = read_parts(table, dim);
        return build("of", [&] { return Shape::union_of(std::move(parts)); });
    }
    case ShapeKind::Difference: {
        std::vector<Shape> parts = read_parts(table, dim);
        return build("of", [&] { return Shape::difference_of(std::move(parts)); });
    }
    }
    table.fail("kind", "unknown shape kind");
}

// A disc is 2D and a sphere 3D; cylinders are 3D, polygons 2D.
void check_kind_dimension(SectionReader& table, const std::string& name, ShapeKind kind, int dim) {
    const bool two_d_only = name == "disc" || kind == ShapeKind::Polygon;
    const bool three_d_only = name == "sphere" || kind == ShapeKind::Cylinder;
    if ((two_d_only && dim != 2) || (three_d_only && dim != 3))
        table.fail("kind", "a " + name + " is " + (two_d_only ? "2D" : "3D") + " but system.dimension = " +
                               std::to_string(dim));
}

}  // namespace

Shape read_shape(SectionReader& table, int dim) {
    if (!table.has("kind")) table.fail("kind", "every shape needs a kind");
    const std::string name = table.text("kind", "");
    const ShapeKind kind = table.choice("kind", "", parse_shape_kind);
    check_kind_dimension(table, name, kind, dim);
    Shape shape = shape_of_kind(table, kind, dim);
    table.finish();
    return shape;
}

TomlValue shape_value(const Shape& s) {
    TomlValue::table_type table;
    table["kind"] = TomlValue(shape_kind_name(s.kind, s.dim));
    switch (s.kind) {
    case ShapeKind::Box:
        table["lo"] = vector_value(s.lo, s.dim);
        table["hi"] = vector_value(s.hi, s.dim);
        break;
    case ShapeKind::Ball:
        table["center"] = vector_value(s.center, s.dim);
        table["radius"] = TomlValue(s.radius);
        break;
    case ShapeKind::Cylinder:
        table["center"] = vector_value(s.center, s.dim);
        table["axis"] = vector_value(s.axis, s.dim);
        table["radius"] = TomlValue(s.radius);
        if (s.length > 0.0) table["length"] = TomlValue(s.length);
        break;
    case ShapeKind::HalfSpace:
        table["point"] = vector_value(s.point, s.dim);
        table["normal"] = vector_value(s.normal, s.dim);
        break;
    case ShapeKind::Polygon: {
        TomlValue::array_type vertices;
        for (const Vec3& v : s.vertices) vertices.push_back(vector_value(v, 2));
        table["vertices"] = TomlValue(vertices);
        break;
    }
    case ShapeKind::Union:
    case ShapeKind::Difference: {
        TomlValue::array_type parts;
        for (const Shape& part : s.parts) parts.push_back(shape_value(part));
        table["of"] = TomlValue(parts);
        break;
    }
    }
    return TomlValue(table);
}

std::string shape_table_rule() {
    return "`kind` one of `\"box\"` (`lo`, `hi`), `\"disc\"` 2D / `\"sphere\"` 3D (`center`, `radius`), "
           "`\"cylinder\"` 3D (`center`, `axis`, `radius`, optional `length`), `\"half_space\"` "
           "(`point`, outward `normal`), `\"polygon\"` 2D (`vertices`), `\"union\"` / `\"difference\"` "
           "(`of = [shapes]`)";
}

}  // namespace mesotherm
