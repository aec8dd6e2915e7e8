// probe_surface_energy / probe_liquid_surface_energy / probe_surface_energy_at: the energy of a
// free surface of the pure pair solid at T = 0, of the liquid branch (the many-body energy alone),
// and of the mixed model at a uniform temperature, from a slab relaxed by damped Newton steps on
// the exact Hessian (docs/theory.md, Part I section 5).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "mesotherm/error.hpp"
#include "mesotherm/lattice.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/physics/conservative_potential.hpp"
#include "mesotherm/probe.hpp"

namespace mesotherm {
namespace {

constexpr double kSkin = 0.05;  ///< neighbour-list shell (the list is rebuilt at every evaluation)

/// Collects d F / d x as a sparse matrix; the Hessian of E is its negative.
class ForcePositionSink final : public JacobianSink {
public:
    explicit ForcePositionSink(int dim) : dim_(dim) {}
    void add(Output out, Block var, int i, int j, const double* block) override {
        if (out != Output::Force || var != Block::Position) return;
        for (int c = 0; c < dim_; ++c)
            for (int r = 0; r < dim_; ++r)
                triplets_.emplace_back(dim_ * i + r, dim_ * j + c, -block[r + dim_ * c]);
    }
    bool wants(Output out, Block var) const override { return out == Output::Force && var == Block::Position; }
    Eigen::SparseMatrix<double> hessian(int size) const {
        Eigen::SparseMatrix<double> h(size, size);
        h.setFromTriplets(triplets_.begin(), triplets_.end());
        return h;
    }

private:
    int dim_;
    std::vector<Eigen::Triplet<double>> triplets_;
};

/// Energy, forces and Hessian of one configuration with every particle at one temperature:
/// the pure pair solid or the liquid branch (constant mixing, T = 0), or the case's own mixing
/// at the probed T (the temperatures are held, so E(x, T) is what relaxes).
class UniformTemperatureSlab {
public:
    UniformTemperatureSlab(const PotentialParams& params, int dim, double temperature)
        : potential_(params, dim), list_(potential_.cutoff(), kSkin), temperature_(temperature) {}
    double range() const { return potential_.cutoff(); }

    PotentialEvaluation evaluate(const Box& box, const Matrix& x) {
        list_.build(box, x);
        return potential_.evaluate(box, list_, x, temperatures(x));
    }
    Eigen::SparseMatrix<double> hessian(const Box& box, const Matrix& x) {
        list_.build(box, x);
        ForcePositionSink sink(box.dim);
        potential_.add_jacobian(box, list_, x, temperatures(x), sink);
        return sink.hessian(static_cast<int>(x.size()));
    }

private:
    Vector temperatures(const Matrix& x) const { return Vector::Constant(x.cols(), temperature_); }
    ConservativePotential potential_;
    NeighborList list_;
    double temperature_;
};

double largest_force(const Matrix& forces) { return forces.colwise().norm().maxCoeff(); }

/// Damped Newton (Levenberg-Marquardt on the Hessian): solve (H + mu I) dx = F, keep the step
/// when the energy drops, else raise mu. The shift also removes the zero modes (translations).
/// Returns the relaxed energy; @p x is updated in place, @p force_left the largest |F| left.
double relax(UniformTemperatureSlab& solid, const Box& box, Matrix& x, double& force_left) {
    PotentialEvaluation e = solid.evaluate(box, x);
    double mu = 1e-8;
    for (int iteration = 0; iteration < 200 && largest_force(e.forces) > 1e-11; ++iteration) {
        const Eigen::SparseMatrix<double> h = solid.hessian(box, x);
        Eigen::SparseMatrix<double> identity(h.rows(), h.cols());
        identity.setIdentity();
        const Eigen::Map<const Vector> force(e.forces.data(), e.forces.size());
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(h + mu * identity);
        Vector dx = solver.info() == Eigen::Success ? Vector(solver.solve(force)) : Vector();
        if (dx.size() == 0 || !dx.allFinite() || dx.dot(force) <= 0.0) {
            mu *= 10.0;
            continue;
        }
        Matrix trial = x + Eigen::Map<const Matrix>(dx.data(), x.rows(), x.cols());
        const PotentialEvaluation t = solid.evaluate(box, trial);
        if (t.energy <= e.energy + 1e-14 * std::abs(e.energy)) {
            x = std::move(trial);
            e = t;
            mu = std::max(mu / 10.0, 1e-12);
        } else {
            mu *= 10.0;
        }
        require(mu < 1e12, "probe: the surface relaxation does not converge (no descent step)");
    }
    force_left = largest_force(e.forces);
    return e.energy;
}

/// Cells along an axis of edge @p cell_edge: at least @p fewest, and a periodic edge longer
/// than twice the list range as the NeighborList demands.
int cells_for(double cell_edge, double range, int fewest) {
    return std::max(fewest, static_cast<int>(std::ceil(2.0 * (range + kSkin) / cell_edge)));
}

/// Relaxed and unrelaxed surface energy of @p params at uniform @p temperature on the
/// reference lattice at its zero-pressure spacing at that temperature.
SurfaceEnergy slab_surface_energy(const PotentialParams& params, int dim, double temperature, const char* what) {
    SurfaceEnergy s;
    s.spacing = probe_potential(params, dim, temperature).spacing;
    require(std::isfinite(s.spacing), std::string("probe: ") + what + " has no zero-pressure spacing at T = " +
                                          std::to_string(temperature));

    UniformTemperatureSlab solid(params, dim, temperature);
    LatticeSpec spec;
    spec.kind = reference_lattice(dim);
    spec.spacing = s.spacing;
    const int normal = dim - 1;  // free surfaces normal to y (2D) or z (3D)
    const double in_plane_edge = dim == 2 ? s.spacing : std::sqrt(2.0) * s.spacing;
    const double normal_edge = dim == 2 ? std::sqrt(3.0) * s.spacing : std::sqrt(2.0) * s.spacing;
    for (int a = 0; a < dim; ++a) spec.cells[a] = cells_for(in_plane_edge, solid.range(), 4);
    spec.cells[normal] = cells_for(normal_edge, solid.range(), dim == 2 ? 8 : 4);
    s.plane = dim == 2 ? "hex close-packed row (10), normal to y" : "fcc (100), normal to z";

    const Lattice bulk = make_lattice(spec);
    const double bulk_energy = solid.evaluate(bulk.box, bulk.positions).energy;
    spec.boundary[normal] = Boundary::Free;
    Lattice slab = make_lattice(spec);
    s.particles = static_cast<int>(slab.positions.cols());
    double area = 1.0;
    for (int a = 0; a < dim; ++a)
        if (a != normal) area *= slab.box.length(a);
    s.unrelaxed = (solid.evaluate(slab.box, slab.positions).energy - bulk_energy) / (2.0 * area);
    s.energy = (relax(solid, slab.box, slab.positions, s.largest_force) - bulk_energy) / (2.0 * area);
    return s;
}

/// @p params with the pair weight held at @p alpha.
PotentialParams with_fixed_weight(const PotentialParams& params, double alpha) {
    PotentialParams fixed = params;
    fixed.mixing = MixingMode::Constant;
    fixed.alpha = alpha;
    return fixed;
}

void require_dimension(int dim) {
    require(dim == 2 || dim == 3, "probe needs dimension 2 or 3, got " + std::to_string(dim));
}

}  // namespace

SurfaceEnergy probe_surface_energy(const PotentialParams& params, int dim) {
    params.validate();
    require_dimension(dim);
    return slab_surface_energy(with_fixed_weight(params, 1.0), dim, 0.0, "the pair solid");
}

SurfaceEnergy probe_liquid_surface_energy(const PotentialParams& params, int dim) {
    params.validate();
    require_dimension(dim);
    return slab_surface_energy(with_fixed_weight(params, 0.0), dim, 0.0, "the liquid branch");
}

SurfaceEnergy probe_surface_energy_at(const PotentialParams& params, int dim, double temperature) {
    params.validate();
    require_dimension(dim);
    // Unbound at this T (Ostermeyer's pair above Tc with no many-body part): no surface, NaNs.
    if (!std::isfinite(probe_potential(params, dim, temperature).spacing)) {
        SurfaceEnergy none;
        none.energy = none.unrelaxed = none.spacing = std::numeric_limits<double>::quiet_NaN();
        return none;
    }
    return slab_surface_energy(params, dim, temperature, "the mixed model");
}

}  // namespace mesotherm
