#pragma once
// Private: which particles each particle's rows of a Jacobian or preconditioner block couple to.

#include <cstdint>
#include <vector>

#include "mesotherm/neighbors.hpp"
#include "mesotherm/pair_geometry.hpp"

namespace mesotherm {

/// For each particle, the particles its rows couple to (itself included), sorted: the columns of
/// its rows in a block's pattern, and so the slot of any coupling (i, j).
struct Neighbourhoods {
    std::vector<std::int64_t> start;   // N + 1
    std::vector<int> members;

    /// Everything within two neighbour-list hops: the exact Jacobian (the many-body Hessian couples
    /// i and j through a common neighbour's density, the dissipation through a common stencil).
    void build_two_hop(const NeighborList& list, int particles);
    /// The neighbour-list neighbours closer than @p radius in @p pairs: the temperature couplings of
    /// the built-in terms for radius = their largest range.
    void build_one_hop(const PairGeometry& pairs, double radius);
    /// Every pair of particles that share a stencil made of the entries of @p pairs flagged in
    /// @p member (symmetric flags): the compact velocity block.
    void build_stencil_sharing(const PairGeometry& pairs, const std::vector<char>& member);

    /// Position of @p j among the members of @p i, or -1.
    std::int64_t position(int i, int j) const;
    std::int64_t size(int i) const { return start[i + 1] - start[i]; }
    int particles() const { return start.empty() ? 0 : static_cast<int>(start.size()) - 1; }
    bool operator==(const Neighbourhoods& other) const { return start == other.start && members == other.members; }
};

}  // namespace mesotherm
