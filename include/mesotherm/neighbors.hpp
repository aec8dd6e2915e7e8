#pragma once
/// @file neighbors.hpp
/// @brief Cell-list neighbour search with a Verlet skin, correct under periodic and free boundaries.

#include <cstdint>
#include <vector>

#include "mesotherm/box.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// One unordered pair of particles, i < j, found within cutoff + skin when the list was built.
struct NeighborPair {
    int i;  ///< first particle index (the smaller)
    int j;  ///< second particle index (> i)
};

/// A Verlet list built from cell lists in O(N) (O(N log N) when particles spread far beyond
/// the box on a free axis, so a runaway particle cannot make the grid huge). Pairs are stored
/// once (i < j) and also as a full per-particle list (CSR: neighbors of i are
/// full_indices()[full_offsets()[i] .. full_offsets()[i+1]], sorted), which owner-computes
/// loops use. Physics terms must still test r against their own cutoff: the list holds every
/// pair within cutoff + skin at build time, and it stays complete for the interaction range
/// while no particle has moved more than skin/2 since (max_displacement()).
class NeighborList {
public:
    /// @p cutoff the largest interaction range, @p skin the extra shell (both > 0).
    NeighborList(double cutoff, double skin);

    /// Rebuilds unconditionally. Throws mesotherm::Error when a periodic edge is shorter than
    /// 2 (cutoff + skin), where the minimum image would miss pairs.
    void build(const Box& box, const ConstMatrixRef& positions);
    /// Rebuilds only when some particle moved more than skin/2 since the last build (or the
    /// particle count changed). Returns true when it rebuilt.
    bool update(const Box& box, const ConstMatrixRef& positions);
    /// Largest distance any particle moved since the last build (infinity before the first
    /// build or for a different particle count). The list is complete while this is <= skin/2.
    double max_displacement(const Box& box, const ConstMatrixRef& positions) const;
    /// True when update() would rebuild.
    bool needs_rebuild(const Box& box, const ConstMatrixRef& positions) const;

    double cutoff() const { return cutoff_; }  ///< largest interaction range, as constructed
    double skin() const { return skin_; }      ///< extra shell beyond cutoff, as constructed
    /// Every pair once (i < j) within cutoff + skin at the last build.
    const std::vector<NeighborPair>& pairs() const { return pairs_; }
    /// N + 1 offsets into full_indices().
    const std::vector<std::int64_t>& full_offsets() const { return full_offsets_; }
    /// Neighbours of every particle, each pair in both directions.
    const std::vector<int>& full_indices() const { return full_indices_; }
    /// For entry e = (i, j) of the full list, the entry holding (j, i).
    const std::vector<std::int64_t>& reverse_entries() const { return reverse_entries_; }
    /// How many times the list has been built; the sparsity pattern changes only then.
    std::int64_t build_count() const { return build_count_; }
    /// The positions of the last build (D x N).
    const Matrix& reference_positions() const { return reference_positions_; }

private:
    double cutoff_;
    double skin_;
    std::vector<NeighborPair> pairs_;
    std::vector<std::int64_t> full_offsets_;
    std::vector<int> full_indices_;
    std::vector<std::int64_t> reverse_entries_;
    Matrix reference_positions_;
    std::int64_t build_count_ = 0;
};

/// Every pair within @p range by an O(N^2) scan (tests and small checks only).
std::vector<NeighborPair> brute_force_pairs(const Box& box, const ConstMatrixRef& positions, double range);

}  // namespace mesotherm
