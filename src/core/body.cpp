#include "mesotherm/body.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <unordered_map>

#include <Eigen/Geometry>

#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

/// Most sites one body may be filled with (as make_lattice's limit).
constexpr double max_body_sites = 1e7;

/// One conventional cell of @p kind at @p spacing: edge lengths and basis points.
struct Cell {
    Vec3 edges = Vec3::Ones();
    Matrix basis;  ///< D x (points per cell)
};

Cell conventional_cell(LatticeKind kind, double spacing) {
    LatticeSpec one;
    one.kind = kind;
    one.cells = {1, 1, 1};
    one.spacing = spacing;
    const Lattice lattice = make_lattice(one);  // all axes periodic: the box is one cell
    Cell cell;
    for (int a = 0; a < lattice.box.dim; ++a) cell.edges[a] = lattice.box.length(a);
    cell.basis = lattice.positions;
    return cell;
}

Eigen::Matrix3d rotation_of(const BodySpec& body, int dim) {
    const double angle = body.orientation * M_PI / 180.0;
    const Vec3 axis = dim == 2 ? Vec3::UnitZ() : body.orientation_axis;
    require(axis.allFinite() && axis.norm() > 0.0, "body '" + body.name + "': orientation_axis must be non-zero");
    return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

bool inside_box(const Box& box, const Vec3& x) {
    for (int a = 0; a < box.dim; ++a) {
        if (x[a] < box.lo[a]) return false;
        if (box.periodic(a) ? x[a] >= box.hi[a] : x[a] > box.hi[a]) return false;
    }
    return true;
}

/// Cell index range [first, last] per axis of the lattice frame covering the corners of
/// @p region; throws when it spans more than max_body_sites cells (checked in floating point,
/// before any index is cast).
std::array<std::array<long, 2>, 3> covering_cells(const BodySpec& body, const Bounds& region,
                                                  const Eigen::Matrix3d& rotation, const Cell& cell, int dim) {
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (int corner = 0; corner < (1 << dim); ++corner) {
        Vec3 p = Vec3::Zero();
        for (int a = 0; a < dim; ++a) p[a] = (corner >> a) & 1 ? region.hi[a] : region.lo[a];
        const Vec3 q = rotation.transpose() * (p - body.offset);
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
    }
    double cells = double(cell.basis.cols());
    Vec3 first = Vec3::Zero(), last = Vec3::Zero();
    for (int a = 0; a < dim; ++a) {
        first[a] = std::floor(lo[a] / cell.edges[a]) - 1.0;
        last[a] = std::floor(hi[a] / cell.edges[a]) + 1.0;
        cells *= last[a] - first[a] + 1.0;
    }
    require(std::isfinite(cells) && cells <= max_body_sites,
            "body '" + body.name + "': filling it would take more than 10 million lattice sites");
    for (int a = 0; a < dim; ++a)
        require(std::abs(first[a]) < 1e15 && std::abs(last[a]) < 1e15,
                "body '" + body.name + "': lies too far from its lattice's origin (offset) to be filled");
    std::array<std::array<long, 2>, 3> range{{{0, 0}, {0, 0}, {0, 0}}};
    for (int a = 0; a < dim; ++a) range[a] = {static_cast<long>(first[a]), static_cast<long>(last[a])};
    return range;
}

/// Particles binned in cubes of edge >= the clearance, so a site's near particles are in
/// the 3^D cubes around its own (wrapped on periodic axes).
class ClearanceGrid {
public:
    ClearanceGrid(const Box& box, double clearance) : box_(box), clearance_(clearance) {
        for (int a = 0; a < box.dim; ++a) {
            counts_[a] = static_cast<long>(std::clamp(std::floor(box.length(a) / clearance), 1.0, max_index));
            edges_[a] = box.periodic(a) ? box.length(a) / double(counts_[a]) : clearance;
        }
    }

    void insert(int index, const double* x) { cells_[key(cell_of(x))].push_back(index); }

    /// True when a binned particle lies closer than the clearance to @p x.
    bool near(const double* x, const Matrix& positions) const {
        const std::array<long, 3> centre = cell_of(x);
        std::set<long> visited;
        const int reach_z = box_.dim == 3 ? 1 : 0;
        for (int dz = -reach_z; dz <= reach_z; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    std::array<long, 3> c = {centre[0] + dx, centre[1] + dy, centre[2] + dz};
                    wrap(c);
                    const long k = key(c);
                    if (!visited.insert(k).second) continue;
                    const auto found = cells_.find(k);
                    if (found == cells_.end()) continue;
                    for (int j : found->second)
                        if (box_.displacement(x, positions.col(j).data()).norm() < clearance_) return true;
                }
        return false;
    }

private:
    std::array<long, 3> cell_of(const double* x) const {
        std::array<long, 3> c{0, 0, 0};
        // Clamped: cubes beyond +-max_index merge, which only joins particles far apart.
        for (int a = 0; a < box_.dim; ++a)
            c[a] = static_cast<long>(std::clamp(std::floor((x[a] - box_.lo[a]) / edges_[a]), -max_index, max_index));
        wrap(c);
        return c;
    }
    void wrap(std::array<long, 3>& c) const {
        for (int a = 0; a < box_.dim; ++a)
            if (box_.periodic(a)) c[a] = ((c[a] % counts_[a]) + counts_[a]) % counts_[a];
    }
    static constexpr double max_index = double((1L << 20) - 2);
    static long key(const std::array<long, 3>& c) {
        // Distinct for cell indices within +-2^20 (clamped to it), far beyond any body.
        return ((c[0] + (1L << 20)) << 42) ^ ((c[1] + (1L << 20)) << 21) ^ (c[2] + (1L << 20));
    }

    Box box_;
    double clearance_;
    std::array<long, 3> counts_{1, 1, 1};
    Vec3 edges_ = Vec3::Ones();
    std::unordered_map<long, std::vector<int>> cells_;
};

/// @p system with @p added columns appended (their mass, temperature, velocity from @p body).
System appended(const System& system, const Matrix& added, const BodySpec& body) {
    const int n = system.size(), extra = static_cast<int>(added.cols()), dim = system.dim();
    Matrix positions(dim, n + extra);
    positions << system.positions(), added;
    System result(system.box(), positions);
    result.velocities().leftCols(n) = system.velocities();
    result.velocities().rightCols(extra).colwise() = body.velocity.head(dim);
    result.temperatures().head(n) = system.temperatures();
    result.temperatures().tail(extra).setConstant(body.temperature);
    result.masses().head(n) = system.masses();
    result.masses().tail(extra).setConstant(body.mass);
    for (const Group& group : system.groups()) result.add_group(group.name, group.members);
    return result;
}

}  // namespace

Matrix body_sites(const BodySpec& body, const Box& box) {
    const int dim = box.dim;
    require(lattice_dimension(body.lattice) == dim, "body '" + body.name + "': lattice '" + to_string(body.lattice) +
                                                        "' is not " + std::to_string(dim) + "-dimensional");
    require(body.shape.dim == dim, "body '" + body.name + "': its shape is not " + std::to_string(dim) + "-dimensional");
    const Cell cell = conventional_cell(body.lattice, body.spacing);
    const Eigen::Matrix3d rotation = rotation_of(body, dim);
    Bounds region = body.shape.bounds();
    for (int a = 0; a < dim; ++a) {
        region.lo[a] = std::max(region.lo[a], box.lo[a]);
        region.hi[a] = std::min(region.hi[a], box.hi[a]);
        if (region.lo[a] > region.hi[a]) return Matrix(dim, 0);
    }
    const auto range = covering_cells(body, region, rotation, cell, dim);

    std::vector<Vec3> sites;
    for (long k = range[2][0]; k <= range[2][1]; ++k)
        for (long j = range[1][0]; j <= range[1][1]; ++j)
            for (long i = range[0][0]; i <= range[0][1]; ++i)
                for (int b = 0; b < cell.basis.cols(); ++b) {
                    Vec3 local = Vec3(double(i), double(j), double(k)).cwiseProduct(cell.edges);
                    for (int a = 0; a < dim; ++a) local[a] += cell.basis(a, b);
                    if (dim == 2) local[2] = 0.0;
                    Vec3 x = rotation * local + body.offset;
                    if (dim == 2) x[2] = 0.0;
                    if (body.shape.contains(x) && inside_box(box, x)) sites.push_back(x);
                }
    Matrix positions(dim, static_cast<Eigen::Index>(sites.size()));
    for (std::size_t n = 0; n < sites.size(); ++n) positions.col(static_cast<Eigen::Index>(n)) = sites[n].head(dim);
    return positions;
}

BodyPlacement place_body(System& system, const BodySpec& body) {
    require(body.clearance > 0.0 && std::isfinite(body.clearance), "body '" + body.name + "': clearance must be > 0");
    require(body.mass > 0.0 && std::isfinite(body.mass), "body '" + body.name + "': mass must be positive");
    require(body.temperature >= 0.0 && std::isfinite(body.temperature),
            "body '" + body.name + "': temperature must be non-negative");
    const Matrix sites = body_sites(body, system.box());
    const int dim = system.dim(), before = system.size();
    // Every particle kept so far, the body's own included, in one matrix the grid indexes.
    Matrix placed(dim, before + sites.cols());
    placed.leftCols(before) = system.positions();
    ClearanceGrid grid(system.box(), body.clearance);
    for (int i = 0; i < before; ++i) grid.insert(i, placed.col(i).data());
    BodyPlacement placement;
    placement.sites = static_cast<int>(sites.cols());
    int kept = before;
    for (Eigen::Index s = 0; s < sites.cols(); ++s) {
        if (grid.near(sites.col(s).data(), placed)) {
            ++placement.dropped;
            continue;
        }
        placed.col(kept) = sites.col(s);
        grid.insert(kept, placed.col(kept).data());
        placement.members.push_back(kept++);
    }
    system = appended(system, placed.middleCols(before, kept - before), body);
    return placement;
}

}  // namespace mesotherm
