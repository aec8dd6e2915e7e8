#include "mesotherm/neighbors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "mesotherm/error.hpp"
#include "core/threading.hpp"

namespace mesotherm {
namespace {

/// A dense grid holds at most this many cells per particle (plus a constant): beyond that a
/// runaway particle on a free axis would make the grid, not the physics, the cost.
constexpr double kMaxCellsPerParticle = 4.0;

/// Uniform grid of cells no smaller than the search range. Dense (one counting sort) while
/// its cell count stays proportional to N; sparse (cells found by sorted keys, O(N log N))
/// when the particles spread far beyond their box on a free axis.
struct CellGrid {
    int dim = 2;
    std::array<std::int64_t, 3> count{1, 1, 1};
    std::array<double, 3> origin{0, 0, 0};
    std::array<double, 3> inverse_width{1, 1, 1};
    std::array<bool, 3> wrap{false, false, false};
    bool sparse = false;

    std::array<std::int64_t, 3> coordinates(const double* x) const {
        std::array<std::int64_t, 3> c{0, 0, 0};
        for (int a = 0; a < dim; ++a) {
            double u = (x[a] - origin[a]) * inverse_width[a];
            if (wrap[a]) u -= count[a] * std::floor(u / count[a]);
            const double clamped = std::clamp(std::floor(u), 0.0, double(count[a] - 1));
            c[a] = static_cast<std::int64_t>(clamped);
        }
        return c;
    }
    std::int64_t key(const std::array<std::int64_t, 3>& c) const {
        return (c[2] * count[1] + c[1]) * count[0] + c[0];
    }
    std::int64_t total() const { return count[0] * count[1] * count[2]; }
};

CellGrid make_grid(const Box& box, const ConstMatrixRef& x, double range) {
    CellGrid grid;
    grid.dim = box.dim;
    // Sparse keys must fit an int64: at most 2^20 cells along each axis.
    constexpr double kMaxCellsPerAxis = double(1 << 20);
    for (int a = 0; a < box.dim; ++a) {
        double lo = box.lo[a];
        double extent = box.length(a);
        if (box.periodic(a)) {
            grid.wrap[a] = true;
        } else if (x.cols() > 0) {
            // Free axes follow the particles, which may have left the nominal box.
            lo = x.row(a).minCoeff();
            extent = std::max(x.row(a).maxCoeff() - lo, range);
        }
        const double cells = std::clamp(std::floor(extent / range), 1.0, kMaxCellsPerAxis);
        grid.origin[a] = lo;
        grid.count[a] = static_cast<std::int64_t>(cells);
        grid.inverse_width[a] = grid.count[a] / extent;
    }
    grid.sparse = double(grid.total()) > kMaxCellsPerParticle * double(x.cols()) + 64.0;
    return grid;
}

/// Particles sorted by cell: members of cell key k are order[start .. end) for the range
/// that cell_range(k) returns.
struct CellIndex {
    std::vector<std::int64_t> particle_key;   // key of each particle's cell
    std::vector<int> order;                   // particles sorted by key (stable: by index within a cell)
    std::vector<std::int64_t> dense_start;    // dense grids: total + 1 offsets into order
    std::vector<std::int64_t> sorted_keys;    // sparse grids: key of order[a]

    void build(const CellGrid& grid, const ConstMatrixRef& x) {
        const int n = static_cast<int>(x.cols());
        particle_key.resize(n);
        for (int i = 0; i < n; ++i) particle_key[i] = grid.key(grid.coordinates(x.col(i).data()));
        order.resize(n);
        if (grid.sparse) {
            for (int i = 0; i < n; ++i) order[i] = i;
            std::stable_sort(order.begin(), order.end(),
                             [&](int a, int b) { return particle_key[a] < particle_key[b]; });
            sorted_keys.resize(n);
            for (int a = 0; a < n; ++a) sorted_keys[a] = particle_key[order[a]];
            return;
        }
        dense_start.assign(grid.total() + 1, 0);
        for (int i = 0; i < n; ++i) ++dense_start[particle_key[i] + 1];
        for (std::int64_t c = 0; c < grid.total(); ++c) dense_start[c + 1] += dense_start[c];
        std::vector<std::int64_t> fill(dense_start.begin(), dense_start.end() - 1);
        for (int i = 0; i < n; ++i) order[fill[particle_key[i]]++] = i;
    }

    std::pair<std::int64_t, std::int64_t> cell_range(const CellGrid& grid, std::int64_t key) const {
        if (!grid.sparse) return {dense_start[key], dense_start[key + 1]};
        const auto range = std::equal_range(sorted_keys.begin(), sorted_keys.end(), key);
        return {range.first - sorted_keys.begin(), range.second - sorted_keys.begin()};
    }
};

/// The distinct cell coordinates next to @p c along one axis (at most 3; fewer on short
/// periodic axes, where wrapping would visit a cell twice, and at free edges).
int adjacent_coordinates(const CellGrid& grid, int axis, std::int64_t c, std::array<std::int64_t, 3>& out) {
    int found = 0;
    for (std::int64_t d = -1; d <= 1; ++d) {
        std::int64_t m = c + d;
        if (grid.wrap[axis]) m = (m % grid.count[axis] + grid.count[axis]) % grid.count[axis];
        if (m < 0 || m >= grid.count[axis]) continue;
        if (std::find(out.begin(), out.begin() + found, m) != out.begin() + found) continue;
        out[found++] = m;
    }
    return found;
}

/// Calls @p visit(j) for every particle j != i within @p range2 (squared) of particle i.
template <class Visit>
void for_each_close(const Box& box, const CellGrid& grid, const CellIndex& cells, const ConstMatrixRef& x,
                    int i, double range2, Visit&& visit) {
    const std::array<std::int64_t, 3> c = grid.coordinates(x.col(i).data());
    std::array<std::array<std::int64_t, 3>, 3> axis{};
    std::array<int, 3> counts{1, 1, 1};
    for (int a = 0; a < grid.dim; ++a) counts[a] = adjacent_coordinates(grid, a, c[a], axis[a]);
    for (int a = grid.dim; a < 3; ++a) axis[a][0] = 0;
    const double* xi = x.col(i).data();
    for (int iz = 0; iz < counts[2]; ++iz)
        for (int iy = 0; iy < counts[1]; ++iy)
            for (int ix = 0; ix < counts[0]; ++ix) {
                const std::int64_t key = grid.key({axis[0][ix], axis[1][iy], axis[2][iz]});
                const auto [begin, end] = cells.cell_range(grid, key);
                for (std::int64_t m = begin; m < end; ++m) {
                    const int j = cells.order[m];
                    if (j == i) continue;
                    const Vec3 d = box.displacement(xi, x.col(j).data());
                    if (d.squaredNorm() < range2) visit(j);
                }
            }
}

}  // namespace

NeighborList::NeighborList(double cutoff, double skin) : cutoff_(cutoff), skin_(skin) {
    require(cutoff > 0.0 && std::isfinite(cutoff), "neighbour list: cutoff must be positive");
    require(skin > 0.0 && std::isfinite(skin), "neighbour list: skin must be positive");
}

void NeighborList::build(const Box& box, const ConstMatrixRef& positions) {
    const double range = cutoff_ + skin_;
    for (int a = 0; a < box.dim; ++a) {
        if (box.periodic(a) && box.length(a) < 2.0 * range) {
            throw Error("neighbour list: periodic box edge " + std::to_string(box.length(a)) + " along axis " +
                        std::to_string(a) + " is shorter than twice the interaction range " +
                        std::to_string(range) + " (minimum image would miss pairs)");
        }
    }
    require(positions.allFinite(), "neighbour list: a position is not finite");
    const int n = static_cast<int>(positions.cols());
    const CellGrid grid = make_grid(box, positions, range);
    CellIndex cells;
    cells.build(grid, positions);
    const double range2 = range * range;

    // Two passes over the particles, each owning its row: count, then fill and sort.
    full_offsets_.assign(n + 1, 0);
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        std::int64_t count = 0;
        for_each_close(box, grid, cells, positions, i, range2, [&](int) { ++count; });
        full_offsets_[i + 1] = count;
    }
    for (int i = 0; i < n; ++i) full_offsets_[i + 1] += full_offsets_[i];
    full_indices_.resize(full_offsets_[n]);
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        std::int64_t next = full_offsets_[i];
        for_each_close(box, grid, cells, positions, i, range2, [&](int j) { full_indices_[next++] = j; });
        std::sort(full_indices_.begin() + full_offsets_[i], full_indices_.begin() + full_offsets_[i + 1]);
    }

    // The reverse of entry (i, j) is the entry (j, i): found in j's sorted row.
    reverse_entries_.resize(full_indices_.size());
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        for (std::int64_t e = full_offsets_[i]; e < full_offsets_[i + 1]; ++e) {
            const int j = full_indices_[e];
            const auto row_begin = full_indices_.begin() + full_offsets_[j];
            const auto row_end = full_indices_.begin() + full_offsets_[j + 1];
            reverse_entries_[e] = std::lower_bound(row_begin, row_end, i) - full_indices_.begin();
        }
    }

    pairs_.clear();
    pairs_.reserve(full_indices_.size() / 2);
    for (int i = 0; i < n; ++i)
        for (std::int64_t e = full_offsets_[i]; e < full_offsets_[i + 1]; ++e)
            if (full_indices_[e] > i) pairs_.push_back({i, full_indices_[e]});
    reference_positions_ = positions;
    ++build_count_;
}

double NeighborList::max_displacement(const Box& box, const ConstMatrixRef& positions) const {
    if (build_count_ == 0 || positions.cols() != reference_positions_.cols() ||
        positions.rows() != reference_positions_.rows()) {
        return std::numeric_limits<double>::infinity();
    }
    // Positions are unwrapped, so the motion since the build needs no minimum image unless a
    // particle was moved by a whole edge (a restart from wrapped positions): fold only then.
    const int dim = static_cast<int>(positions.rows());
    double largest2 = 0.0;
    for (Eigen::Index i = 0; i < positions.cols(); ++i) {
        double r2 = 0.0;
        bool far = false;
        for (int a = 0; a < dim; ++a) {
            const double d = positions(a, i) - reference_positions_(a, i);
            far = far || (box.periodic(a) && std::abs(d) > 0.5 * box.length(a));
            r2 += d * d;
        }
        if (far) r2 = box.displacement(reference_positions_.col(i).data(), positions.col(i).data()).squaredNorm();
        largest2 = std::max(largest2, r2);
    }
    return std::sqrt(largest2);
}

bool NeighborList::needs_rebuild(const Box& box, const ConstMatrixRef& positions) const {
    return !(max_displacement(box, positions) <= 0.5 * skin_);
}

bool NeighborList::update(const Box& box, const ConstMatrixRef& positions) {
    if (!needs_rebuild(box, positions)) return false;
    build(box, positions);
    return true;
}

std::vector<NeighborPair> brute_force_pairs(const Box& box, const ConstMatrixRef& positions, double range) {
    std::vector<NeighborPair> pairs;
    const int n = static_cast<int>(positions.cols());
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            const Vec3 d = box.displacement(positions.col(i).data(), positions.col(j).data());
            if (d.squaredNorm() < range * range) pairs.push_back({i, j});
        }
    return pairs;
}

}  // namespace mesotherm
