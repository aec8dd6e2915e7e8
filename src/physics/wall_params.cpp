#include "mesotherm/physics/wall_params.hpp"

#include <cmath>
#include <string>

#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

// The unshifted 9-3 potential and its derivatives at h > 0.
WallEnergy lj93(double eps, double sigma, double h) {
    const double s3 = std::pow(sigma / h, 3), s9 = s3 * s3 * s3;
    WallEnergy e;
    e.energy = eps * (2.0 / 15.0 * s9 - s3);
    e.slope = eps * (-6.0 / 5.0 * s9 + 3.0 * s3) / h;
    e.curvature = eps * (12.0 * s9 - 12.0 * s3) / (h * h);
    return e;
}

}  // namespace

std::string to_string(WallPotential potential) { return name_of(wall_potential_names, potential); }
WallPotential parse_wall_potential(const std::string& name) {
    return parse_enum(wall_potential_names, name, "wall potential");
}

void WallParams::validate() const {
    require(point.allFinite() && velocity.allFinite(), "wall: point and velocity must be finite");
    require(normal.allFinite() && normal.norm() > 0.0, "wall: normal must be a finite non-zero vector");
    require(std::isfinite(strength) && strength > 0.0, "wall: strength must be finite and > 0");
    require(std::isfinite(sigma) && sigma > 0.0, "wall: sigma must be finite and > 0");
    require(std::isfinite(cutoff) && cutoff > 0.0, "wall: cutoff must be finite and > 0");
    require(!shape || shape->dim == 2 || shape->dim == 3, "wall: shape must be 2D or 3D");
}

std::string to_string(WallSide side) { return name_of(wall_side_names, side); }
WallSide parse_wall_side(const std::string& name) { return parse_enum(wall_side_names, name, "wall side"); }

void check_wall_fits(const WallParams& wall, const Box& box) {
    for (int axis = 0; axis < box.dim; ++axis) {
        if (!box.periodic(axis)) continue;
        if (!wall.shape) {
            require(wall.normal[axis] == 0.0,
                    "wall: the normal has a component along periodic axis " + std::to_string(axis));
            continue;
        }
        const Bounds b = wall.shape->bounds();
        require(wall.velocity[axis] == 0.0, "wall: the shape moves along periodic axis " + std::to_string(axis) +
                                                " (a shape is not repeated across a periodic axis)");
        require(b.lo[axis] - wall.cutoff >= box.lo[axis] && b.hi[axis] + wall.cutoff <= box.hi[axis],
                "wall: the shape, widened by its cutoff, leaves the box along periodic axis " + std::to_string(axis) +
                    " (a shape is not repeated across a periodic axis: set system.boundary free there)");
    }
}

WallEnergy WallParams::energy(double h) const {
    if (h >= cutoff) return {};
    if (potential == WallPotential::Harmonic) return {strength * (h - cutoff) * (h - cutoff), 2.0 * strength * (h - cutoff), 2.0 * strength};
    WallEnergy e = lj93(strength, sigma, h);
    e.energy -= lj93(strength, sigma, cutoff).energy;  // zero at the cutoff, as LAMMPS shifts it
    return e;
}

}  // namespace mesotherm
