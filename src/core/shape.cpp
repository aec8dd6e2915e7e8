#include "mesotherm/shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

Bounds everything() { return {Vec3::Constant(-inf), Vec3::Constant(inf)}; }

bool finite_point(const Vec3& x, int dim) { return x.head(dim).allFinite(); }

void require_same_dimension(const std::vector<Shape>& parts, const char* what) {
    for (const Shape& part : parts)
        require(part.dim == parts.front().dim, std::string(what) + ": every part must have the same dimension");
}

// Twice the signed area of a polygon (shoelace formula).
double twice_signed_area(const std::vector<Vec3>& v) {
    double sum = 0.0;
    for (std::size_t k = 0; k < v.size(); ++k) {
        const Vec3& a = v[k];
        const Vec3& b = v[(k + 1) % v.size()];
        sum += a[0] * b[1] - b[0] * a[1];
    }
    return sum;
}

// Even-odd crossing rule; points on an edge count as inside.
bool polygon_contains(const std::vector<Vec3>& v, const Vec3& x) {
    bool inside = false;
    for (std::size_t k = 0, prev = v.size() - 1; k < v.size(); prev = k++) {
        const Vec3& a = v[k];
        const Vec3& b = v[prev];
        const Vec3 ab = b - a, ax = x - a;
        const double cross = ab[0] * ax[1] - ab[1] * ax[0];
        const double along = ab.head<2>().dot(ax.head<2>());
        const double scale = ab.head<2>().squaredNorm();
        if (std::abs(cross) <= 1e-12 * scale && along >= 0.0 && along <= scale) return true;
        if ((a[1] > x[1]) != (b[1] > x[1]) && x[0] < a[0] + (x[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]))
            inside = !inside;
    }
    return inside;
}

// Bounds of a cylinder: exact for an infinite one only along axes it is perpendicular to.
Bounds cylinder_bounds(const Shape& s) {
    const Vec3 unit = s.axis.normalized();
    if (s.length <= 0.0) {
        Bounds b = everything();
        for (int a = 0; a < 3; ++a)
            if (unit[a] == 0.0) {
                b.lo[a] = s.center[a] - s.radius;
                b.hi[a] = s.center[a] + s.radius;
            }
        return b;
    }
    Bounds b;
    for (int a = 0; a < 3; ++a) {
        // The end discs' extent along axis a: half-length times |axis_a| plus radius times sin.
        const double reach =
            0.5 * s.length * std::abs(unit[a]) + s.radius * std::sqrt(std::max(0.0, 1.0 - unit[a] * unit[a]));
        b.lo[a] = s.center[a] - reach;
        b.hi[a] = s.center[a] + reach;
    }
    return b;
}

// An axis-aligned half-space is bounded on its normal's axis.
Bounds half_space_bounds(const Shape& s) {
    Bounds b = everything();
    int nonzero = 0, axis = 0;
    for (int a = 0; a < s.dim; ++a)
        if (s.normal[a] != 0.0) ++nonzero, axis = a;
    if (nonzero == 1) {
        if (s.normal[axis] > 0.0)
            b.hi[axis] = s.point[axis];
        else
            b.lo[axis] = s.point[axis];
    }
    return b;
}

}  // namespace

ShapeKind parse_shape_kind(const std::string& name) { return parse_enum(shape_kind_names, name, "shape kind"); }

std::string shape_kind_name(ShapeKind kind, int dim) {
    if (kind == ShapeKind::Ball) return dim == 2 ? "disc" : "sphere";
    return name_of(shape_kind_names, kind);
}

Shape Shape::box(int dim, const Vec3& lo, const Vec3& hi) {
    require(dim == 2 || dim == 3, "box: dimension must be 2 or 3");
    for (int a = 0; a < dim; ++a)
        require(lo[a] < hi[a], "box: lo must be below hi on axis " + std::to_string(a));
    Shape s;
    s.kind = ShapeKind::Box;
    s.dim = dim;
    s.lo = lo;
    s.hi = hi;
    return s;
}

Shape Shape::ball(int dim, const Vec3& center, double radius) {
    require(dim == 2 || dim == 3, "ball: dimension must be 2 or 3");
    require(finite_point(center, dim), "ball: center must be finite");
    require(radius > 0.0 && std::isfinite(radius), "radius must be > 0");
    Shape s;
    s.kind = ShapeKind::Ball;
    s.dim = dim;
    s.center = center;
    s.radius = radius;
    return s;
}

Shape Shape::cylinder(const Vec3& center, const Vec3& axis, double radius, double length) {
    require(center.allFinite(), "cylinder: center must be finite");
    require(axis.allFinite() && axis.norm() > 0.0, "cylinder: axis must be a non-zero vector");
    require(radius > 0.0 && std::isfinite(radius), "radius must be > 0");
    require(length >= 0.0 && std::isfinite(length), "length must be >= 0");
    Shape s;
    s.kind = ShapeKind::Cylinder;
    s.dim = 3;
    s.center = center;
    s.axis = axis;  // kept as given (the case file writes it back); used normalised
    s.radius = radius;
    s.length = length;
    return s;
}

Shape Shape::half_space(int dim, const Vec3& point, const Vec3& normal) {
    require(dim == 2 || dim == 3, "half_space: dimension must be 2 or 3");
    require(finite_point(point, dim), "half_space: point must be finite");
    Vec3 n = Vec3::Zero();
    n.head(dim) = normal.head(dim);
    require(n.allFinite() && n.norm() > 0.0, "normal must be a non-zero vector");
    Shape s;
    s.kind = ShapeKind::HalfSpace;
    s.dim = dim;
    s.point = point;
    s.normal = n;  // kept as given; only its direction matters
    return s;
}

Shape Shape::polygon(std::vector<Vec3> vertices) {
    require(vertices.size() >= 3, "a polygon needs at least 3 vertices, got " + std::to_string(vertices.size()));
    for (const Vec3& v : vertices) require(finite_point(v, 2), "polygon: vertices must be finite");
    require(std::abs(twice_signed_area(vertices)) > 0.0, "polygon: the vertices enclose no area");
    Shape s;
    s.kind = ShapeKind::Polygon;
    s.dim = 2;
    s.vertices = std::move(vertices);
    return s;
}

Shape Shape::union_of(std::vector<Shape> parts) {
    require(!parts.empty(), "a union needs at least 1 shape");
    require_same_dimension(parts, "union");
    Shape s;
    s.kind = ShapeKind::Union;
    s.dim = parts.front().dim;
    s.parts = std::move(parts);
    return s;
}

Shape Shape::difference_of(std::vector<Shape> parts) {
    require(parts.size() >= 2, "a difference needs at least 2 shapes (the first minus the others)");
    require_same_dimension(parts, "difference");
    Shape s;
    s.kind = ShapeKind::Difference;
    s.dim = parts.front().dim;
    s.parts = std::move(parts);
    return s;
}

bool Shape::contains(const Vec3& x) const {
    switch (kind) {
    case ShapeKind::Box:
        for (int a = 0; a < dim; ++a)
            if (x[a] < lo[a] || x[a] > hi[a]) return false;
        return true;
    case ShapeKind::Ball: return (x - center).head(dim).squaredNorm() <= radius * radius;
    case ShapeKind::Cylinder: {
        const Vec3 d = x - center, unit = axis.normalized();
        const double along = d.dot(unit);
        if (length > 0.0 && std::abs(along) > 0.5 * length) return false;
        return (d - along * unit).squaredNorm() <= radius * radius;
    }
    case ShapeKind::HalfSpace: return (x - point).head(dim).dot(normal.head(dim)) <= 0.0;
    case ShapeKind::Polygon: return polygon_contains(vertices, x);
    case ShapeKind::Union:
        return std::any_of(parts.begin(), parts.end(), [&](const Shape& part) { return part.contains(x); });
    case ShapeKind::Difference:
        if (!parts.front().contains(x)) return false;
        return std::none_of(parts.begin() + 1, parts.end(), [&](const Shape& part) { return part.contains(x); });
    }
    return false;
}

Bounds Shape::bounds() const {
    switch (kind) {
    case ShapeKind::Box: return {lo, hi};
    case ShapeKind::Ball: return {center - Vec3::Constant(radius), center + Vec3::Constant(radius)};
    case ShapeKind::Cylinder: return cylinder_bounds(*this);
    case ShapeKind::HalfSpace: return half_space_bounds(*this);
    case ShapeKind::Polygon: {
        Bounds b{Vec3::Constant(inf), Vec3::Constant(-inf)};
        for (const Vec3& v : vertices) {
            b.lo = b.lo.cwiseMin(v);
            b.hi = b.hi.cwiseMax(v);
        }
        return b;
    }
    case ShapeKind::Union: {
        Bounds b{Vec3::Constant(inf), Vec3::Constant(-inf)};
        for (const Shape& part : parts) {
            const Bounds p = part.bounds();
            b.lo = b.lo.cwiseMin(p.lo);
            b.hi = b.hi.cwiseMax(p.hi);
        }
        return b;
    }
    case ShapeKind::Difference: return parts.front().bounds();
    }
    return everything();
}

}  // namespace mesotherm
