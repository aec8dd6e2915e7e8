#pragma once
/// @file shape.hpp
/// @brief Solid shapes for bodies: box, ball (disc/sphere), cylinder, half-space, polygon,
/// and their union and difference.
///
/// A Shape is a small value: one kind, its parameters, and for union and difference the
/// shapes it is made of. contains() tells whether a point lies inside (boundary included);
/// bounds() is an axis-aligned box around it (infinite where the shape is unbounded);
/// signed_distance() the distance from its surface with two derivatives (for walls).

#include <string>
#include <vector>

#include "mesotherm/enum_names.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// The kinds of Shape.
enum class ShapeKind { Box, Ball, Cylinder, HalfSpace, Polygon, Union, Difference };

/// The names of the shape kinds (case key body.shape.kind); "disc" (2D) and "sphere" (3D) are a ball.
inline constexpr EnumName<ShapeKind> shape_kind_names[] = {
    {ShapeKind::Box, "box"},           {ShapeKind::Ball, "disc"},
    {ShapeKind::Ball, "sphere", Spelling::Alias},
    {ShapeKind::Cylinder, "cylinder"}, {ShapeKind::HalfSpace, "half_space"},
    {ShapeKind::Polygon, "polygon"},   {ShapeKind::Union, "union"},
    {ShapeKind::Difference, "difference"}};
/// The value named @p name in shape_kind_names; throws mesotherm::Error listing the known names.
ShapeKind parse_shape_kind(const std::string& name);
/// The name of @p kind for dimension @p dim ("disc" or "sphere" for a ball).
std::string shape_kind_name(ShapeKind kind, int dim);

/// An axis-aligned bounding box; entries may be infinite.
struct Bounds {
    Vec3 lo;  ///< lower corner
    Vec3 hi;  ///< upper corner
};

/// The signed distance of a point from a shape's surface, negative inside, with its gradient
/// and Hessian in the point (entries past D are zero). Where the nearest surface point jumps
/// (the medial axis: a box's diagonals inside, the seam of a union or difference) the value is
/// continuous but the gradient is not; either side's derivatives are returned there.
struct SurfaceDistance {
    double value = 0.0;                                 ///< < 0 inside, 0 on the surface, > 0 outside
    Vec3 gradient = Vec3::Zero();                       ///< d value / dx: the unit outward normal where smooth
    Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();  ///< d2 value / dx2 (symmetric)
};

/// A solid in D = 2 or 3 dimensions. Build one with the named constructors.
struct Shape {
    ShapeKind kind = ShapeKind::Box;  ///< what the parameters mean
    int dim = 2;                      ///< D; entries past D are unused
    Vec3 lo = Vec3::Zero();           ///< box: lower corner
    Vec3 hi = Vec3::Zero();           ///< box: upper corner
    Vec3 center = Vec3::Zero();       ///< ball: centre; cylinder: a point on the axis (mid-length)
    double radius = 0.0;              ///< ball, cylinder
    Vec3 axis = Vec3::UnitZ();        ///< cylinder: axis direction (unit)
    double length = 0.0;              ///< cylinder: length along the axis; 0: infinite
    Vec3 point = Vec3::Zero();        ///< half-space: a point on its plane
    Vec3 normal = Vec3::UnitX();      ///< half-space: outward unit normal (inside: (x - point) . normal <= 0)
    std::vector<Vec3> vertices;       ///< polygon (2D): vertices in order, either orientation
    /// union: the shapes joined; difference: the first shape minus every other one.
    std::vector<Shape> parts;

    /// The box lo <= x <= hi; throws mesotherm::Error unless lo < hi on every axis.
    static Shape box(int dim, const Vec3& lo, const Vec3& hi);
    /// A disc (2D) or sphere (3D); throws unless radius > 0.
    static Shape ball(int dim, const Vec3& center, double radius);
    /// A 3D cylinder of @p radius around the line through @p center along @p axis, of
    /// @p length centred on @p center (0: infinite); throws on a zero axis or radius <= 0.
    static Shape cylinder(const Vec3& center, const Vec3& axis, double radius, double length = 0.0);
    /// The half-space behind the plane through @p point with outward @p normal (non-zero).
    static Shape half_space(int dim, const Vec3& point, const Vec3& normal);
    /// A simple 2D polygon; throws with fewer than 3 vertices or zero area.
    static Shape polygon(std::vector<Vec3> vertices);
    /// Points inside any of @p parts (at least one, all of the same D).
    static Shape union_of(std::vector<Shape> parts);
    /// Points inside @p parts[0] and inside none of the others (at least two, same D).
    static Shape difference_of(std::vector<Shape> parts);

    /// True when @p x (first D entries used) lies inside or on the boundary.
    bool contains(const Vec3& x) const;
    /// The signed distance of @p x from the surface (src/core/shape_distance.cpp): exact for a
    /// box, ball, cylinder, half-space and polygon (the nearest face, edge or vertex). A union
    /// takes its parts' minimum, a difference A - B the maximum of A's and of -B's (the usual
    /// composition): exact where the chosen part's nearest point lies on the whole shape's
    /// surface, otherwise an estimate of the right sign. Zero gradient at a ball's centre or
    /// on a cylinder's axis, where every direction is nearest.
    SurfaceDistance signed_distance(const Vec3& x) const;
    /// A box containing the shape (a difference: its first part's); infinite where unbounded.
    Bounds bounds() const;
};

}  // namespace mesotherm
