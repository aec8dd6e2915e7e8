#pragma once
/// @file pair_geometry.hpp
/// @brief Displacements and distances of every neighbour-list entry at one state, computed once
///        per evaluation and shared by every physics term.

#include <cstdint>
#include <vector>

#include "mesotherm/box.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// A read-only view of the pair geometry over the full neighbour list. Entry e of particle i
/// (offsets[i] <= e < offsets[i+1]) is the pair (i, neighbors[e]) with d_e = x_j - x_i
/// (minimum image) and distance[e] = |d_e|, or +infinity beyond range (no sqrt spent there).
struct PairGeometry {
    int dim = 2;                              ///< D
    int particles = 0;                        ///< N
    double range = 0.0;                       ///< distances below range are exact
    const std::int64_t* offsets = nullptr;    ///< N + 1 entry offsets
    const int* neighbors = nullptr;           ///< j of each entry, sorted per particle
    const std::int64_t* reverse = nullptr;    ///< entry of (j, i) for entry (i, j)
    const double* displacement = nullptr;     ///< D x entries, column-major
    const double* distance = nullptr;         ///< entries

    /// Number of entries (twice the number of pairs).
    std::int64_t entries() const { return particles > 0 ? offsets[particles] : 0; }
};

/// Owns the arrays behind a PairGeometry; build() allocates only when the list grew.
class PairGeometryBuffer {
public:
    /// Computes the geometry of every entry of @p list at positions @p x (D x N) for pairs
    /// closer than @p range (which must not exceed the list's cutoff + skin).
    void build(const Box& box, const NeighborList& list, const ConstMatrixRef& x, double range);
    /// The geometry of the last build (its pointers stay valid until the next build).
    const PairGeometry& view() const { return view_; }

private:
    std::vector<double> displacement_;
    std::vector<double> distance_;
    PairGeometry view_;
};

}  // namespace mesotherm
