#include "mesotherm/pair_geometry.hpp"

#include <cmath>
#include <limits>

#include "mesotherm/error.hpp"
#include "core/threading.hpp"

namespace mesotherm {
namespace {

/// Returns true when every entry has a positive distance.
template <int Dim>
bool fill(const Box& box, const NeighborList& list, const ConstMatrixRef& x, double range, double* displacement,
          double* distance) {
    double edge[Dim], half_edge[Dim], inverse_edge[Dim];
    bool periodic[Dim];
    for (int a = 0; a < Dim; ++a) {
        periodic[a] = box.periodic(a);
        edge[a] = box.length(a);
        half_edge[a] = 0.5 * edge[a];
        inverse_edge[a] = 1.0 / edge[a];
    }
    const double range2 = range * range;
    const double infinity = std::numeric_limits<double>::infinity();
    const std::int64_t* offsets = list.full_offsets().data();
    const int* neighbors = list.full_indices().data();
    const double* positions = x.data();
    const int n = static_cast<int>(x.cols());
    bool distinct = true;
#pragma omp parallel for schedule(static) if (worth_threading(n)) reduction(&& : distinct)
    for (int i = 0; i < n; ++i) {
        const double* xi = positions + std::int64_t(i) * Dim;
        for (std::int64_t e = offsets[i]; e < offsets[i + 1]; ++e) {
            const double* xj = positions + std::int64_t(neighbors[e]) * Dim;
            double* d = displacement + e * Dim;
            double r2 = 0.0;
            for (int a = 0; a < Dim; ++a) {
                double da = xj[a] - xi[a];
                // Positions are unwrapped: usually within half an edge, else fold (rare, slow path).
                if (periodic[a] && std::abs(da) > half_edge[a]) da -= edge[a] * std::nearbyint(da * inverse_edge[a]);
                d[a] = da;
                r2 += da * da;
            }
            distance[e] = r2 < range2 ? std::sqrt(r2) : infinity;
            distinct = distinct && r2 > 0.0;
        }
    }
    return distinct;
}

[[noreturn]] void throw_coincident(const NeighborList& list, const double* distance) {
    const auto& offsets = list.full_offsets();
    for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
        for (std::int64_t e = offsets[i]; e < offsets[i + 1]; ++e)
            if (!(distance[e] > 0.0)) {
                throw Error("particles " + std::to_string(i) + " and " + std::to_string(list.full_indices()[e]) +
                            " coincide");
            }
    throw Error("pair geometry: two particles coincide");
}

}  // namespace

void PairGeometryBuffer::build(const Box& box, const NeighborList& list, const ConstMatrixRef& x, double range) {
    const int n = static_cast<int>(x.cols());
    require(static_cast<int>(list.full_offsets().size()) == n + 1,
            "pair geometry: the neighbour list was not built for these particles");
    require(range <= list.cutoff() + list.skin(), "pair geometry: range exceeds the neighbour list's reach");
    const std::size_t entries = list.full_indices().size();
    const int dim = static_cast<int>(x.rows());
    displacement_.resize(entries * dim);
    distance_.resize(entries);
    const bool distinct = dim == 2 ? fill<2>(box, list, x, range, displacement_.data(), distance_.data())
                                   : fill<3>(box, list, x, range, displacement_.data(), distance_.data());
    if (!distinct) throw_coincident(list, distance_.data());
    view_.dim = dim;
    view_.particles = n;
    view_.range = range;
    view_.offsets = list.full_offsets().data();
    view_.neighbors = list.full_indices().data();
    view_.reverse = list.reverse_entries().data();
    view_.displacement = displacement_.data();
    view_.distance = distance_.data();
}

}  // namespace mesotherm
