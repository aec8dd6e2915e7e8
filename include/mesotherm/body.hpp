#pragma once
/// @file body.hpp
/// @brief Bodies: a Shape filled with a lattice of its own (kind, spacing, orientation,
/// offset), with its own mass, temperature and velocity, placed into a System.

#include <string>
#include <vector>

#include "mesotherm/box.hpp"
#include "mesotherm/lattice.hpp"
#include "mesotherm/shape.hpp"
#include "mesotherm/system.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// One body: where it is (shape), how it is filled (lattice) and its initial state.
struct BodySpec {
    std::string name;                        ///< the body's name (a group may name it)
    Shape shape;                             ///< the solid the lattice fills
    LatticeKind lattice = LatticeKind::Hex;  ///< crystal structure; must match the shape's D
    double spacing = 1.0;                    ///< nearest-neighbour distance of its lattice
    /// Rotation of the lattice in degrees, counter-clockwise about orientation_axis (2D: about z).
    double orientation = 0.0;
    Vec3 orientation_axis = Vec3::UnitZ();   ///< 3D: the rotation axis (non-zero)
    Vec3 offset = Vec3::Zero();              ///< where the lattice's origin site sits
    double mass = 1.0;                       ///< mass of each of its particles (> 0)
    double temperature = 0.0;                ///< initial temperature of its particles (>= 0)
    Vec3 velocity = Vec3::Zero();            ///< initial velocity of its particles
    /// A site closer than this to a particle placed before it is dropped (> 0).
    double clearance = 0.9;
};

/// The sites of @p body's lattice that lie inside its shape and inside @p box (lo <= x <= hi
/// on free axes, lo <= x < hi on periodic ones, so no site is its own periodic image), as
/// D x n positions in lattice order. Throws mesotherm::Error when the lattice's dimension
/// differs from the box's or the fill would exceed 10 million sites.
Matrix body_sites(const BodySpec& body, const Box& box);

/// What place_body did with one body's sites.
struct BodyPlacement {
    std::vector<int> members;  ///< indices of the particles it added (sorted)
    int sites = 0;             ///< lattice sites inside the shape and the box
    int dropped = 0;           ///< sites dropped for being closer than clearance to one placed before
};

/// Appends the sites of @p body to @p system in order, each with the body's mass,
/// temperature and velocity, dropping a site closer than body.clearance (minimum image) to
/// any particle already in the system, its own earlier sites included. Groups are kept.
BodyPlacement place_body(System& system, const BodySpec& body);

}  // namespace mesotherm
