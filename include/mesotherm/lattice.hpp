#pragma once
/// @file lattice.hpp
/// @brief Perfect crystals: hex and square in 2D, fcc and simple cubic in 3D.

#include <array>
#include <string>

#include "mesotherm/box.hpp"
#include "mesotherm/enum_names.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// The lattices mesotherm builds.
enum class LatticeKind { Hex, Square, Fcc, SimpleCubic };

/// The names of the lattices (case key system.lattice, Python System.from_lattice); "simple_cubic" is "sc".
inline constexpr EnumName<LatticeKind> lattice_kind_names[] = {{LatticeKind::Hex, "hex"},
                                                               {LatticeKind::Square, "square"},
                                                               {LatticeKind::Fcc, "fcc"},
                                                               {LatticeKind::SimpleCubic, "sc"},
                                                               {LatticeKind::SimpleCubic, "simple_cubic", Spelling::Alias}};

/// The value named @p name in lattice_kind_names; throws mesotherm::Error listing the known names.
LatticeKind parse_lattice_kind(const std::string& name);
/// The name of @p kind in lattice_kind_names.
std::string to_string(LatticeKind kind);
/// 2 for hex and square, 3 for fcc and simple cubic.
int lattice_dimension(LatticeKind kind);
/// Number of nearest neighbours: hex 6, square 4, fcc 12, simple cubic 6.
int coordination_number(LatticeKind kind);
/// The reference lattice of docs/theory.md (Part I) for dimension @p dim: hex in 2D, fcc in 3D.
LatticeKind reference_lattice(int dim);

/// A lattice request: kind, conventional cells per axis and nearest-neighbour spacing.
struct LatticeSpec {
    LatticeKind kind = LatticeKind::Hex;                       ///< crystal structure; fixes D
    std::array<int, 3> cells{10, 10, 1};                       ///< cells along x, y, z (z ignored in 2D)
    double spacing = 1.0;                                      ///< nearest-neighbour distance
    /// Boundary kind of each axis of the built box.
    std::array<Boundary, 3> boundary{Boundary::Periodic, Boundary::Periodic, Boundary::Periodic};
};

/// A built crystal: positions (D x N) and the box around them.
struct Lattice {
    Box box;           ///< the box around the crystal (see make_lattice)
    Matrix positions;  ///< D x N lattice sites
};

/// Builds the crystal. Conventional cells: hex uses the rectangular 2-atom cell
/// (a, sqrt(3) a); fcc the 4-atom cube of edge sqrt(2) a. On periodic axes the box edge is
/// cells times the cell edge, so the crystal is perfect across the boundary; on free axes
/// the box spans the crystal plus half a cell on each side.
Lattice make_lattice(const LatticeSpec& spec);

}  // namespace mesotherm
