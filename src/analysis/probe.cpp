#include "mesotherm/probe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesotherm/error.hpp"
#include "mesotherm/physics/density_kernel.hpp"
#include "mesotherm/physics/many_body.hpp"
#include "mesotherm/physics/mixing.hpp"
#include "mesotherm/physics/pair_potential.hpp"

namespace mesotherm {
namespace {

/// Energy per particle of the perfect reference lattice, split into parts, with its first and
/// second derivative along one homogeneous deformation path t.
struct LatticeEnergy {
    double pair = 0.0, d_pair = 0.0, dd_pair = 0.0;  ///< (1/2) sum_k phi_k and its t-derivatives
    double many = 0.0, d_many = 0.0, dd_many = 0.0;  ///< V*(n) and its t-derivatives
};

/// Where one neighbour sits on a deformation path: r(t), dr/dt, d2r/dt2 at the probed t.
struct PathPoint {
    double r, dr, ddr;
};

/// Lattice sums over the infinite reference crystal (the same as a periodic crystal in any
/// box larger than twice the range, which is what the NeighborList demands anyway).
class ReferenceLattice {
public:
    ReferenceLattice(const PotentialParams& params, int dim)
        : dim_(dim), pair_(params), kernel_(params, dim),
          many_(params, dim, kernel_.exponent(), kernel_.reference_density()) {
        const double reach = std::max(params.pair_cutoff, params.kernel_radius);
        unit_vectors_ = reference_neighbor_vectors(dim, reach / kSmallestSpacing);
    }

    const DensityKernel& kernel() const { return kernel_; }
    double range() const { return std::max(pair_.cutoff(), kernel_.radius()); }
    static constexpr double kSmallestSpacing = 0.8;  ///< in units of r0; the scan starts here

    /// Energies along @p path, a callable mapping a unit-spacing neighbour vector to its PathPoint.
    template <class Path>
    LatticeEnergy energy(double s, const Path& path) const {
        LatticeEnergy e;
        double n = 0.0, dn = 0.0, ddn = 0.0;
        for (Eigen::Index m = 0; m < unit_vectors_.cols(); ++m) {
            Vec3 d = Vec3::Zero();
            d.head(dim_) = unit_vectors_.col(m);
            const PathPoint p = path(d);
            if (p.r >= range()) continue;
            const PairTerms t = pair_.terms(p.r);
            e.pair += 0.5 * t.energy(s);
            e.d_pair += 0.5 * t.first(s) * p.dr;
            e.dd_pair += 0.5 * (t.second(s) * p.dr * p.dr + t.first(s) * p.ddr);
            const KernelValue k = kernel_.evaluate(p.r);
            n += k.value;
            dn += k.first * p.dr;
            ddn += k.second * p.dr * p.dr + k.first * p.ddr;
        }
        const EmbeddingValue v = many_.evaluate(n);
        e.many = v.value;
        e.d_many = v.first * dn;
        e.dd_many = v.second * dn * dn + v.first * ddn;
        return e;
    }

    /// Energies at nearest-neighbour spacing @p a; derivatives with respect to a.
    LatticeEnergy at_spacing(double a, double s) const {
        return energy(s, [a](const Vec3& d) { return PathPoint{a * d.norm(), d.norm(), 0.0}; });
    }

    /// Spacing a, dilated by (1 + t/D) in every direction: t is the volumetric strain.
    LatticeEnergy volumetric(double a, double s) const {
        const double D = dim_;
        return energy(s, [a, D](const Vec3& d) { return PathPoint{a * d.norm(), a * d.norm() / D, 0.0}; });
    }

    /// Spacing a, deformed by F = I + t (e_x e_y^T + e_y e_x^T)/2 (traceless; t = engineering shear).
    LatticeEnergy shear(double a, double s) const {
        return energy(s, [a](const Vec3& d) {
            const double len = d.norm();
            const Vec3 gd(0.5 * d.y(), 0.5 * d.x(), 0.0);
            const double dgd = d.dot(gd);
            return PathPoint{a * len, a * dgd / len, a * (gd.squaredNorm() / len - dgd * dgd / (len * len * len))};
        });
    }

    /// Volume (area) per particle at spacing a: hex sqrt(3)/2 a^2, fcc a^3/sqrt(2).
    double volume_per_particle(double a) const {
        return dim_ == 2 ? 0.5 * std::sqrt(3.0) * a * a : a * a * a / std::sqrt(2.0);
    }

private:
    int dim_;
    PairPotential pair_;
    DensityKernel kernel_;
    ManyBodyEnergy many_;
    Matrix unit_vectors_;
};

/// d e_mix / d a at spacing a: zero where the pressure vanishes.
double energy_slope(const ReferenceLattice& lattice, double a, double alpha, double s) {
    const LatticeEnergy e = lattice.at_spacing(a, s);
    return alpha * e.d_pair + (1.0 - alpha) * e.d_many;
}

/// The smallest spacing where the mixed energy per particle has a minimum (slope - to +),
/// or +infinity when the slope stays negative up to the range (no bound crystal: a gas).
double zero_pressure_spacing(const ReferenceLattice& lattice, double r0, double alpha, double s) {
    const double step = 0.005 * r0;
    double lo = ReferenceLattice::kSmallestSpacing * r0;
    const double f_start = energy_slope(lattice, lo, alpha, s);
    // Round-off near the cutoffs leaves slopes of order 1e-17: not a minimum but a gas.
    const double noise = 1e-12 * std::abs(f_start);
    require(f_start < 0.0, "probe: the lattice is not under compression at spacing 0.8 r0; cannot bracket "
                        "the zero-pressure spacing");
    while (lo < lattice.range()) {
        const double hi = lo + step;
        const double f_hi = energy_slope(lattice, hi, alpha, s);
        if (f_hi > noise) {
            double a = lo, b = hi;
            for (int it = 0; it < 200 && b - a > 1e-15 * r0; ++it) {
                const double mid = 0.5 * (a + b);
                (energy_slope(lattice, mid, alpha, s) < 0.0 ? a : b) = mid;
            }
            return 0.5 * (a + b);
        }
        lo = hi;
    }
    return std::numeric_limits<double>::infinity();
}

}  // namespace

ProbeResult probe_potential(const PotentialParams& params, int dim, double temperature) {
    params.validate();
    require(dim == 2 || dim == 3, "probe needs dimension 2 or 3, got " + std::to_string(dim));
    require(std::isfinite(temperature), "probe temperature must be finite");
    const ReferenceLattice lattice(params, dim);
    const double alpha = pair_weight(params, temperature).value;
    const double s = attraction_scale(params, temperature).value;

    ProbeResult result;
    result.temperature = temperature;
    result.kernel_exponent = lattice.kernel().exponent();
    result.spacing = zero_pressure_spacing(lattice, params.r0, alpha, s);
    if (std::isfinite(result.spacing)) {
        const LatticeEnergy e = lattice.at_spacing(result.spacing, s);
        result.energy_pair = e.pair;
        result.energy_many = e.many;
    }
    // Affine moduli at the reference state (spacing r0, n = n0): second derivatives of the
    // energy per reference volume along the volumetric and the traceless shear path.
    const double v0 = lattice.volume_per_particle(params.r0);
    const LatticeEnergy bulk = lattice.volumetric(params.r0, s);
    const LatticeEnergy shear = lattice.shear(params.r0, s);
    result.bulk_pair = bulk.dd_pair / v0;
    result.bulk_many = bulk.dd_many / v0;
    result.shear_pair = shear.dd_pair / v0;
    result.shear_many = shear.dd_many / v0;
    result.bulk_mix = alpha * result.bulk_pair + (1.0 - alpha) * result.bulk_many;
    result.shear_mix = alpha * result.shear_pair + (1.0 - alpha) * result.shear_many;
    return result;
}

}  // namespace mesotherm
