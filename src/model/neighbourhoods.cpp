#include "model/neighbourhoods.hpp"

#include <algorithm>

namespace mesotherm {
namespace {

/// Appends @p hood (sorted and made unique here) as the next particle's members.
void append_sorted(std::vector<int>& hood, Neighbourhoods& out) {
    std::sort(hood.begin(), hood.end());
    hood.erase(std::unique(hood.begin(), hood.end()), hood.end());
    out.members.insert(out.members.end(), hood.begin(), hood.end());
    out.start.push_back(std::int64_t(out.members.size()));
}

void reset(Neighbourhoods& out) {
    out.start.assign(1, 0);
    out.members.clear();
}

}  // namespace

void Neighbourhoods::build_two_hop(const NeighborList& list, int particles) {
    const auto& off = list.full_offsets();
    const auto& idx = list.full_indices();
    reset(*this);
    std::vector<int> hood;
    for (int i = 0; i < particles; ++i) {
        hood.assign(1, i);
        for (std::int64_t a = off[i]; a < off[i + 1]; ++a) {
            const int j = idx[a];
            hood.push_back(j);
            for (std::int64_t b = off[j]; b < off[j + 1]; ++b) hood.push_back(idx[b]);
        }
        append_sorted(hood, *this);
    }
}

void Neighbourhoods::build_one_hop(const PairGeometry& pairs, double radius) {
    reset(*this);
    std::vector<int> hood;
    for (int i = 0; i < pairs.particles; ++i) {
        hood.assign(1, i);
        for (std::int64_t e = pairs.offsets[i]; e < pairs.offsets[i + 1]; ++e)
            if (pairs.distance[e] < radius) hood.push_back(pairs.neighbors[e]);
        append_sorted(hood, *this);
    }
}

void Neighbourhoods::build_stencil_sharing(const PairGeometry& pairs, const std::vector<char>& member) {
    reset(*this);
    std::vector<int> hood;
    // Flags are symmetric, so the stencils holding k are k's own and those of its members: row k
    // couples to every member of each.
    for (int k = 0; k < pairs.particles; ++k) {
        hood.assign(1, k);
        for (std::int64_t e = pairs.offsets[k]; e < pairs.offsets[k + 1]; ++e) {
            if (!member[std::size_t(e)]) continue;
            const int j = pairs.neighbors[e];
            hood.push_back(j);
            for (std::int64_t f = pairs.offsets[j]; f < pairs.offsets[j + 1]; ++f)
                if (member[std::size_t(f)]) hood.push_back(pairs.neighbors[f]);
        }
        append_sorted(hood, *this);
    }
}

std::int64_t Neighbourhoods::position(int i, int j) const {
    const auto first = members.begin() + start[i], last = members.begin() + start[i + 1];
    const auto it = std::lower_bound(first, last, j);
    return (it != last && *it == j) ? std::int64_t(it - first) : -1;
}

}  // namespace mesotherm
