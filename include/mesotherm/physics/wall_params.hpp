#pragma once
/// @file wall_params.hpp
/// @brief A smooth wall: a plane (point, unit normal, optionally moving) or a shape's surface
///        that repels every particle within a cutoff of it through a wall potential U(h) of the
///        distance h on the allowed side (LAMMPS' fix wall/lj93, wall/harmonic and wall/region;
///        docs/loads.md).

#include <optional>
#include <string>

#include "mesotherm/box.hpp"
#include "mesotherm/enum_names.hpp"
#include "mesotherm/shape.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// The wall potential U(h), h = (x - p(t)) . n the distance from the plane on the normal's side.
enum class WallPotential {
    /// U = eps [(2/15)(sigma/h)^9 - (sigma/h)^3] - U(cutoff) for 0 < h < cutoff (0 beyond); its
    /// minimum lies at h = (2/5)^(1/6) sigma. A particle at h <= 0 is refused (a step too large).
    Lj93,
    /// U = eps (h - cutoff)^2 for h < cutoff (0 beyond): purely repulsive, any h.
    Harmonic
};

/// The names of the wall potentials (case key wall.potential).
inline constexpr EnumName<WallPotential> wall_potential_names[] = {{WallPotential::Lj93, "lj93"},
                                                                  {WallPotential::Harmonic, "harmonic"}};
/// The name of @p potential in wall_potential_names.
std::string to_string(WallPotential potential);
/// Inverse of to_string(WallPotential); throws mesotherm::Error listing the known names.
WallPotential parse_wall_potential(const std::string& name);

/// Which side of a shape's surface the particles are kept on.
enum class WallSide {
    Inside,  ///< kept inside the shape (a container, a die channel): h = -signed distance
    Outside  ///< kept out of it (an indenter, a die block): h = signed distance
};

/// The names of the sides (case key wall.side).
inline constexpr EnumName<WallSide> wall_side_names[] = {{WallSide::Inside, "inside"}, {WallSide::Outside, "outside"}};
/// The name of @p side in wall_side_names.
std::string to_string(WallSide side);
/// Inverse of to_string(WallSide); throws mesotherm::Error listing the known names.
WallSide parse_wall_side(const std::string& name);

/// U(h) and its first two derivatives.
struct WallEnergy {
    double energy = 0.0;      ///< U
    double slope = 0.0;       ///< dU/dh (the force on a particle is -slope n)
    double curvature = 0.0;   ///< d2U/dh2
};

/// One smooth wall: the plane (point, normal), or with a shape the shape's surface, h then the
/// distance from its nearest point (Shape::signed_distance) on @p side. Lengths and energies in
/// the model's units.
struct WallParams {
    Vec3 point = Vec3::Zero();        ///< plane: a point of the plane at t = 0
    Vec3 normal = Vec3(0, 1, 0);      ///< plane: the side the particles are on (normalised by the model)
    std::optional<Shape> shape;       ///< when set the wall is this shape's surface (point, normal unused)
    WallSide side = WallSide::Inside; ///< shape: the side the particles are kept on
    Vec3 velocity = Vec3::Zero();     ///< the plane or shape moves: it is translated by velocity t
    WallPotential potential = WallPotential::Lj93;
    double strength = 1.0;            ///< eps (> 0)
    double sigma = 1.0;               ///< sigma (> 0; lj93 only)
    double cutoff = 2.5;              ///< the wall acts for h < cutoff (> 0)

    /// Throws mesotherm::Error naming the parameter when a value is out of range.
    void validate() const;
    /// U(h) and its derivatives; zero for h >= cutoff.
    WallEnergy energy(double h) const;
};

/// Throws mesotherm::Error when @p wall does not fit @p box: a distance along a periodic axis
/// would not be periodic, so a plane's normal must have no component along one; a shape wall
/// sees positions folded into the box along it, so the shape must rest along it and stay,
/// widened by the cutoff, inside the box (then the folded image is the only one in reach).
void check_wall_fits(const WallParams& wall, const Box& box);

}  // namespace mesotherm
