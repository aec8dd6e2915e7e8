// Shape::signed_distance: the distance from a shape's surface with its gradient and Hessian,
// for walls on a shape (src/physics/terms/wall_term.cpp needs both for the exact Jacobian).
#include <algorithm>
#include <cmath>
#include <limits>

#include "mesotherm/shape.hpp"

namespace mesotherm {
namespace {

using Mat3 = Eigen::Matrix3d;

// The identity on the first @p dim axes.
Mat3 identity(int dim) {
    Mat3 m = Mat3::Zero();
    for (int a = 0; a < dim; ++a) m(a, a) = 1.0;
    return m;
}

SurfaceDistance negated(SurfaceDistance d) {
    d.value = -d.value;
    d.gradient = -d.gradient;
    d.hessian = -d.hessian;
    return d;
}

// |r| with gradient r/|r| and Hessian (P - u u^T)/|r|, P the projection @p plane that r lies in.
SurfaceDistance length_of(const Vec3& r, const Mat3& plane) {
    SurfaceDistance d;
    d.value = r.norm();
    if (d.value == 0.0) return d;  // every direction is nearest: no preferred one
    d.gradient = r / d.value;
    d.hessian = (plane - d.gradient * d.gradient.transpose()) / d.value;
    return d;
}

// The distance from the point @p p (first @p dim axes).
SurfaceDistance from_point(const Vec3& x, const Vec3& p, int dim) {
    Vec3 r = Vec3::Zero();
    r.head(dim) = (x - p).head(dim);
    return length_of(r, identity(dim));
}

// A box-like solid given by its excesses q_k(x) <= 0 (inside when all are): outside, the
// distance is the length of the positive excesses (the nearest face, edge or corner); inside,
// the largest excess (the nearest face). Each q_k comes with its own derivatives.
SurfaceDistance from_excesses(const SurfaceDistance* q, int count) {
    double squares = 0.0;
    for (int k = 0; k < count; ++k)
        if (q[k].value > 0.0) squares += q[k].value * q[k].value;
    const auto lower = [](const SurfaceDistance& a, const SurfaceDistance& b) { return a.value < b.value; };
    if (squares == 0.0) return *std::max_element(q, q + count, lower);
    // f = sqrt(sum q_k^2): grad f = sum q_k grad q_k / f,
    // Hess f = (sum (grad q_k grad q_k^T + q_k Hess q_k) - grad f grad f^T) / f.
    SurfaceDistance d;
    d.value = std::sqrt(squares);
    Mat3 sum = Mat3::Zero();
    for (int k = 0; k < count; ++k) {
        if (q[k].value <= 0.0) continue;
        d.gradient += q[k].value * q[k].gradient;
        sum += q[k].gradient * q[k].gradient.transpose() + q[k].value * q[k].hessian;
    }
    d.gradient /= d.value;
    d.hessian = (sum - d.gradient * d.gradient.transpose()) / d.value;
    return d;
}

SurfaceDistance box_distance(const Shape& s, const Vec3& x) {
    SurfaceDistance q[3];
    for (int a = 0; a < s.dim; ++a) {
        const double middle = 0.5 * (s.lo[a] + s.hi[a]), half = 0.5 * (s.hi[a] - s.lo[a]);
        const double side = x[a] >= middle ? 1.0 : -1.0;
        q[a].value = side * (x[a] - middle) - half;
        q[a].gradient[a] = side;
    }
    return from_excesses(q, s.dim);
}

// Excesses of the radius and (finite only) of the half-length along the axis.
SurfaceDistance cylinder_distance(const Shape& s, const Vec3& x) {
    const Vec3 unit = s.axis.normalized(), d = x - s.center;
    const double along = d.dot(unit);
    SurfaceDistance q[2];
    q[0] = length_of(d - along * unit, Mat3::Identity() - unit * unit.transpose());
    q[0].value -= s.radius;
    if (s.length <= 0.0) return q[0];
    const double side = along >= 0.0 ? 1.0 : -1.0;
    q[1].value = side * along - 0.5 * s.length;
    q[1].gradient = side * unit;
    return from_excesses(q, 2);
}

SurfaceDistance half_space_distance(const Shape& s, const Vec3& x) {
    Vec3 n = Vec3::Zero();
    n.head(s.dim) = s.normal.head(s.dim).normalized();
    SurfaceDistance d;
    d.value = (x - s.point).dot(n);
    d.gradient = n;
    return d;
}

// The distance from the nearest edge (its interior: the line; an end: the vertex), signed by
// containment.
SurfaceDistance polygon_distance(const Shape& s, const Vec3& x) {
    const std::vector<Vec3>& v = s.vertices;
    double best = std::numeric_limits<double>::infinity();
    SurfaceDistance nearest;
    for (std::size_t k = 0; k < v.size(); ++k) {
        const Vec3 a(v[k][0], v[k][1], 0.0), b(v[(k + 1) % v.size()][0], v[(k + 1) % v.size()][1], 0.0);
        const Vec3 ab = b - a, ax(x[0] - a[0], x[1] - a[1], 0.0);
        const double t = ax.dot(ab) / ab.squaredNorm();
        SurfaceDistance d;
        if (t <= 0.0 || t >= 1.0) {
            d = from_point(x, t <= 0.0 ? a : b, 2);
        } else {
            Vec3 normal(ab[1], -ab[0], 0.0);
            normal.normalize();
            if (normal.dot(ax) < 0.0) normal = -normal;  // towards x
            d.value = normal.dot(ax);
            d.gradient = normal;
        }
        if (d.value < best) best = d.value, nearest = d;
    }
    return s.contains(x) ? negated(nearest) : nearest;
}

}  // namespace

SurfaceDistance Shape::signed_distance(const Vec3& x) const {
    switch (kind) {
    case ShapeKind::Box: return box_distance(*this, x);
    case ShapeKind::Ball: {
        SurfaceDistance d = from_point(x, center, dim);
        d.value -= radius;
        return d;
    }
    case ShapeKind::Cylinder: return cylinder_distance(*this, x);
    case ShapeKind::HalfSpace: return half_space_distance(*this, x);
    case ShapeKind::Polygon: return polygon_distance(*this, x);
    case ShapeKind::Union: {
        SurfaceDistance best = parts.front().signed_distance(x);
        for (std::size_t k = 1; k < parts.size(); ++k) {
            SurfaceDistance d = parts[k].signed_distance(x);
            if (d.value < best.value) best = d;
        }
        return best;
    }
    case ShapeKind::Difference: {
        SurfaceDistance best = parts.front().signed_distance(x);
        for (std::size_t k = 1; k < parts.size(); ++k) {
            SurfaceDistance d = negated(parts[k].signed_distance(x));
            if (d.value > best.value) best = d;
        }
        return best;
    }
    }
    return {};
}

}  // namespace mesotherm
