#include "mesotherm/neighbors.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

/// Uniform grid of cells no smaller than the search range, one per axis setting.
struct CellGrid {
    int dim = 2;
    std::array<int, 3> count{1, 1, 1};
    std::array<double, 3> origin{0, 0, 0};
    std::array<double, 3> width{1, 1, 1};
    std::array<bool, 3> wrap{false, false, false};

    int cell_of(const double* x) const {
        int index = 0;
        for (int a = dim - 1; a >= 0; --a) {
            double u = (x[a] - origin[a]) / width[a];
            if (wrap[a]) u -= count[a] * std::floor(u / count[a]);
            const int c = std::clamp(static_cast<int>(std::floor(u)), 0, count[a] - 1);
            index = index * count[a] + c;
        }
        return index;
    }
    int total() const { return count[0] * count[1] * (dim == 3 ? count[2] : 1); }
};

CellGrid make_grid(const Box& box, const ConstMatrixRef& x, double range) {
    CellGrid grid;
    grid.dim = box.dim;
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
        grid.origin[a] = lo;
        grid.count[a] = std::max(1, static_cast<int>(std::floor(extent / range)));
        grid.count[a] = std::min(grid.count[a], 1 << 20);
        grid.width[a] = extent / grid.count[a];
    }
    return grid;
}

/// Cells adjacent to @p cell (itself included), each listed once even on short periodic axes.
std::vector<int> stencil(const CellGrid& grid, int cell) {
    std::array<int, 3> c{0, 0, 0};
    int rest = cell;
    for (int a = 0; a < grid.dim; ++a) {
        c[a] = rest % grid.count[a];
        rest /= grid.count[a];
    }
    std::vector<int> cells;
    const int kz = grid.dim == 3 ? 1 : 0;
    for (int dz = -kz; dz <= kz; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                std::array<int, 3> n{c[0] + dx, c[1] + dy, c[2] + dz};
                bool inside = true;
                int index = 0;
                for (int a = grid.dim - 1; a >= 0; --a) {
                    if (grid.wrap[a]) n[a] = (n[a] + grid.count[a]) % grid.count[a];
                    if (n[a] < 0 || n[a] >= grid.count[a]) inside = false;
                    index = index * grid.count[a] + n[a];
                }
                if (inside) cells.push_back(index);
            }
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    return cells;
}

}  // namespace

NeighborList::NeighborList(double cutoff, double skin) : cutoff_(cutoff), skin_(skin) {
    require(cutoff > 0.0 && std::isfinite(cutoff), "neighbour list: cutoff must be positive");
    require(skin > 0.0 && std::isfinite(skin), "neighbour list: skin must be positive");
}

void NeighborList::build(const Box& box, const ConstMatrixRef& positions) {
    const double range = cutoff_ + skin_;
    for (int a = 0; a < box.dim; ++a) {
        require(!box.periodic(a) || box.length(a) >= 2.0 * range,
                "neighbour list: periodic box edge " + std::to_string(box.length(a)) + " along axis " +
                    std::to_string(a) + " is shorter than twice the interaction range " +
                    std::to_string(range) + " (minimum image would miss pairs)");
    }
    require(positions.allFinite(), "neighbour list: a position is not finite");
    const int n = static_cast<int>(positions.cols());
    const CellGrid grid = make_grid(box, positions, range);

    // Counting sort of particles into cells.
    std::vector<int> cell_of(n);
    std::vector<int> cell_start(grid.total() + 1, 0);
    for (int i = 0; i < n; ++i) {
        cell_of[i] = grid.cell_of(positions.col(i).data());
        ++cell_start[cell_of[i] + 1];
    }
    for (int c = 0; c < grid.total(); ++c) cell_start[c + 1] += cell_start[c];
    std::vector<int> members(n);
    std::vector<int> fill(cell_start.begin(), cell_start.end() - 1);
    for (int i = 0; i < n; ++i) members[fill[cell_of[i]]++] = i;

    const double range2 = range * range;
    pairs_.clear();
    for (int c = 0; c < grid.total(); ++c) {
        for (int other : stencil(grid, c)) {
            for (int a = cell_start[c]; a < cell_start[c + 1]; ++a) {
                const int i = members[a];
                for (int b = cell_start[other]; b < cell_start[other + 1]; ++b) {
                    const int j = members[b];
                    if (j <= i) continue;
                    const Vec3 d = box.displacement(positions.col(i).data(), positions.col(j).data());
                    if (d.squaredNorm() < range2) pairs_.push_back({i, j});
                }
            }
        }
    }
    std::sort(pairs_.begin(), pairs_.end(),
              [](const NeighborPair& p, const NeighborPair& q) { return p.i != q.i ? p.i < q.i : p.j < q.j; });

    full_offsets_.assign(n + 1, 0);
    for (const NeighborPair& p : pairs_) {
        ++full_offsets_[p.i + 1];
        ++full_offsets_[p.j + 1];
    }
    for (int i = 0; i < n; ++i) full_offsets_[i + 1] += full_offsets_[i];
    full_indices_.resize(full_offsets_[n]);
    std::vector<std::int64_t> next(full_offsets_.begin(), full_offsets_.end() - 1);
    for (const NeighborPair& p : pairs_) {
        full_indices_[next[p.i]++] = p.j;
        full_indices_[next[p.j]++] = p.i;
    }
    for (int i = 0; i < n; ++i) {
        std::sort(full_indices_.begin() + full_offsets_[i], full_indices_.begin() + full_offsets_[i + 1]);
    }
    reference_positions_ = positions;
    ++build_count_;
}

bool NeighborList::needs_rebuild(const Box& box, const ConstMatrixRef& positions) const {
    if (build_count_ == 0 || positions.cols() != reference_positions_.cols() ||
        positions.rows() != reference_positions_.rows()) {
        return true;
    }
    const double limit2 = 0.25 * skin_ * skin_;
    for (Eigen::Index i = 0; i < positions.cols(); ++i) {
        const Vec3 d = box.displacement(reference_positions_.col(i).data(), positions.col(i).data());
        if (d.squaredNorm() > limit2) return true;
    }
    return false;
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
