#include "mesotherm/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

/// Most particles a lattice may have: far beyond what one process integrates, and below
/// where the cell counts' product or the state size would overflow.
constexpr long max_lattice_particles = 10'000'000;

/// Conventional cell: edge lengths (in units of the spacing) and basis points.
struct UnitCell {
    Vec3 edges;
    std::vector<Vec3> basis;
};

UnitCell unit_cell(LatticeKind kind) {
    const double h = std::sqrt(3.0);
    const double c = std::sqrt(2.0);
    switch (kind) {
    case LatticeKind::Hex: return {Vec3(1.0, h, 0.0), {Vec3(0, 0, 0), Vec3(0.5, 0.5 * h, 0)}};
    case LatticeKind::Square: return {Vec3(1.0, 1.0, 0.0), {Vec3(0, 0, 0)}};
    case LatticeKind::SimpleCubic: return {Vec3(1.0, 1.0, 1.0), {Vec3(0, 0, 0)}};
    case LatticeKind::Fcc:
        return {Vec3(c, c, c),
                {Vec3(0, 0, 0), Vec3(0.5 * c, 0.5 * c, 0), Vec3(0.5 * c, 0, 0.5 * c), Vec3(0, 0.5 * c, 0.5 * c)}};
    }
    throw Error("unknown lattice kind");
}

}  // namespace

LatticeKind parse_lattice_kind(const std::string& name) { return parse_enum(lattice_kind_names, name, "lattice"); }

std::string to_string(LatticeKind kind) { return name_of(lattice_kind_names, kind); }

int lattice_dimension(LatticeKind kind) {
    return (kind == LatticeKind::Hex || kind == LatticeKind::Square) ? 2 : 3;
}

int coordination_number(LatticeKind kind) {
    switch (kind) {
    case LatticeKind::Hex: return 6;
    case LatticeKind::Square: return 4;
    case LatticeKind::Fcc: return 12;
    case LatticeKind::SimpleCubic: return 6;
    }
    return 0;
}

LatticeKind reference_lattice(int dim) {
    require(dim == 2 || dim == 3, "dimension must be 2 or 3, got " + std::to_string(dim));
    return dim == 2 ? LatticeKind::Hex : LatticeKind::Fcc;
}

Lattice make_lattice(const LatticeSpec& spec) {
    const int dim = lattice_dimension(spec.kind);
    require(spec.spacing > 0.0 && std::isfinite(spec.spacing), "lattice: spacing must be positive");
    for (int a = 0; a < dim; ++a) {
        require(spec.cells[a] >= 1, "lattice: cells must be at least 1 along every axis");
    }
    const UnitCell cell = unit_cell(spec.kind);
    const Vec3 edge = cell.edges * spec.spacing;
    const int nz = dim == 3 ? spec.cells[2] : 1;
    // In floating point first: the product of three int cell counts overflows any integer.
    const double wanted = double(spec.cells[0]) * double(spec.cells[1]) * double(nz) * double(cell.basis.size());
    require(wanted <= double(max_lattice_particles),
            "lattice: cells " + std::to_string(spec.cells[0]) + " x " + std::to_string(spec.cells[1]) +
                (dim == 3 ? " x " + std::to_string(nz) : std::string()) + " make " + std::to_string(static_cast<long long>(std::min(wanted, 9e18))) +
                " particles, more than the " + std::to_string(max_lattice_particles) + " a lattice may have");
    const long count = long(spec.cells[0]) * spec.cells[1] * nz * long(cell.basis.size());

    Lattice lattice;
    lattice.positions.resize(dim, count);
    long n = 0;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < spec.cells[1]; ++j)
            for (int i = 0; i < spec.cells[0]; ++i)
                for (const Vec3& b : cell.basis) {
                    const Vec3 p = Vec3(i, j, k).cwiseProduct(edge) + b * spec.spacing;
                    for (int a = 0; a < dim; ++a) lattice.positions(a, n) = p[a];
                    ++n;
                }

    Box& box = lattice.box;
    box.dim = dim;
    for (int a = 0; a < dim; ++a) {
        box.boundary[a] = spec.boundary[a];
        const double extent = spec.cells[a] * edge[a];
        // A free axis gets half a cell of margin so the crystal sits inside its box.
        box.lo[a] = box.periodic(a) ? 0.0 : -0.5 * edge[a];
        box.hi[a] = extent;
    }
    return lattice;
}

}  // namespace mesotherm
