// Exact derivatives of the conservative potential: Jacobian blocks and the matrix-free product.
// Both read the per-particle values of an evaluation (ConservativeWorkspace) and the shared pair
// geometry, and allocate nothing once the workspace fits the neighbour list.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "mesotherm/error.hpp"
#include "mesotherm/physics/conservative_potential.hpp"
#include "core/threading.hpp"

namespace mesotherm {
namespace {

template <int Dim> using Mat = Eigen::Matrix<double, Dim, Dim>;
template <int Dim> using Vec = Eigen::Matrix<double, Dim, 1>;

/// Second derivatives of one bond's energy w_ij phi_ij + (beta_i V*_i + beta_j V*_j)|_bond,
/// seen from particle i (q_i and tt_ii belong to i, q_j and tt_jj to j).
struct BondDerivatives {
    double d1 = 0.0;     ///< dE/dr at fixed n in V*' (the force magnitude c)
    double d2 = 0.0;     ///< d2E/dr2 at fixed n in V*'
    double q_i = 0.0;    ///< d(dE/dr)/dT_i; F_i = c e gives dF_i/dT_i = q_i e, dg_i/dx_i = -q_i e^T
    double q_j = 0.0;    ///< d(dE/dr)/dT_j
    double tt_ii = 0.0;  ///< this bond's share of d2E/dT_i^2
    double tt_jj = 0.0;  ///< this bond's share of d2E/dT_j^2
    double tt_ij = 0.0;  ///< d2E/dT_i dT_j
    double kernel_slope = 0.0;  ///< K'(r)
};

/// The radial functions of one bond at distance @p r with their derivatives.
struct BondFunctions {
    const PairPotential& pair;
    const DensityKernel& kernel;

    BondDerivatives at(double r, const ConservativeWorkspace& w, int i, int j) const {
        const PairTerms terms = r < pair.cutoff() ? pair.terms(r) : PairTerms{};
        const KernelValue k = r < kernel.radius() ? kernel.evaluate(r) : KernelValue{};
        const TemperatureFactor& ai = w.alpha[i];
        const TemperatureFactor& aj = w.alpha[j];
        const TemperatureFactor& si = w.scale[i];
        const TemperatureFactor& sj = w.scale[j];
        const double s_mean = 0.5 * (si.value + sj.value);
        const double weight = 0.5 * (ai.value + aj.value);
        const double embed_sum = w.embed_slope[i] + w.embed_slope[j];
        const double phi = terms.energy(s_mean);
        const double dphi = terms.first(s_mean);
        const double A = terms.attraction;
        BondDerivatives d;
        d.kernel_slope = k.first;
        d.d1 = weight * dphi + embed_sum * k.first;
        d.d2 = weight * terms.second(s_mean) + embed_sum * k.second;
        d.q_i = 0.5 * ai.first * dphi - 0.5 * weight * si.first * terms.d_attraction - ai.first * w.embed[i].first * k.first;
        d.q_j = 0.5 * aj.first * dphi - 0.5 * weight * sj.first * terms.d_attraction - aj.first * w.embed[j].first * k.first;
        d.tt_ii = 0.5 * ai.second * phi - 0.5 * ai.first * si.first * A - 0.5 * weight * si.second * A;
        d.tt_jj = 0.5 * aj.second * phi - 0.5 * aj.first * sj.first * A - 0.5 * weight * sj.second * A;
        d.tt_ij = -0.25 * A * (ai.first * sj.first + aj.first * si.first);
        return d;
    }
};

template <int Dim>
void add_blocks(const BondFunctions& f, const PairGeometry& g, const ConservativeWorkspace& cw,
                ConservativeJacobianWorkspace& w, JacobianSink& sink) {
    const int n = g.particles;
    w.tt_diagonal.resize(n);
    for (int i = 0; i < n; ++i) w.tt_diagonal[i] = -cw.alpha[i].second * cw.embed[i].value;  // beta'' V*
    const Mat<Dim> identity = Mat<Dim>::Identity();
    for (int i = 0; i < n; ++i) {
        for (std::int64_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
            const int j = g.neighbors[e];
            const double r = g.distance[e];
            if (j < i || !(r < g.range)) continue;  // each bond once, from its lower index
            const BondDerivatives d = f.at(r, cw, i, j);
            const Vec<Dim> unit = Eigen::Map<const Vec<Dim>>(g.displacement + e * Dim) / r;
            // Radial part: d2E/dx_i2 = U'' e e^T + (U'/r)(I - e e^T) with n fixed in V*'.
            const Mat<Dim> eet = unit * unit.transpose();
            const Mat<Dim> hessian = d.d2 * eet + (d.d1 / r) * (identity - eet);
            const Mat<Dim> minus_hessian = -hessian;
            sink.add(Output::Force, Block::Position, i, i, minus_hessian.data());
            sink.add(Output::Force, Block::Position, j, j, minus_hessian.data());
            sink.add(Output::Force, Block::Position, i, j, hessian.data());
            sink.add(Output::Force, Block::Position, j, i, hessian.data());

            const Vec<Dim> fq_i = d.q_i * unit, fq_j = d.q_j * unit;
            const Vec<Dim> mfq_i = -fq_i, mfq_j = -fq_j;
            sink.add(Output::Force, Block::Temperature, i, i, fq_i.data());
            sink.add(Output::Force, Block::Temperature, i, j, fq_j.data());
            sink.add(Output::Force, Block::Temperature, j, i, mfq_i.data());
            sink.add(Output::Force, Block::Temperature, j, j, mfq_j.data());
            sink.add(Output::TemperatureGradient, Block::Position, i, i, mfq_i.data());
            sink.add(Output::TemperatureGradient, Block::Position, i, j, fq_i.data());
            sink.add(Output::TemperatureGradient, Block::Position, j, i, mfq_j.data());
            sink.add(Output::TemperatureGradient, Block::Position, j, j, fq_j.data());

            w.tt_diagonal[i] += d.tt_ii;
            w.tt_diagonal[j] += d.tt_jj;
            if (d.tt_ij != 0.0) {
                sink.add(Output::TemperatureGradient, Block::Temperature, i, j, &d.tt_ij);
                sink.add(Output::TemperatureGradient, Block::Temperature, j, i, &d.tt_ij);
            }
        }
    }
    for (int i = 0; i < n; ++i)
        if (w.tt_diagonal[i] != 0.0) sink.add(Output::TemperatureGradient, Block::Temperature, i, i, &w.tt_diagonal[i]);

    // Two-hop: beta_k V*''(n_k) grad n_k grad n_k^T couples every two particles that move n_k.
    const double kernel_radius = f.kernel.radius();
    for (int k = 0; k < n; ++k) {
        const double coefficient = (1.0 - cw.alpha[k].value) * cw.embed[k].second;
        if (coefficient == 0.0) continue;
        w.hop_particle.assign(1, k);
        w.hop_gradient.assign(Dim, 0.0);
        for (std::int64_t e = g.offsets[k]; e < g.offsets[k + 1]; ++e) {
            const double r = g.distance[e];
            if (!(r < kernel_radius)) continue;
            const double slope = f.kernel.evaluate(r).first;
            if (slope == 0.0) continue;
            w.hop_particle.push_back(g.neighbors[e]);
            for (int a = 0; a < Dim; ++a) {
                const double ga = slope * g.displacement[e * Dim + a] / r;  // d n_k / d x_m
                w.hop_gradient.push_back(ga);
                w.hop_gradient[a] -= ga;                                     // d n_k / d x_k
            }
        }
        const std::size_t members = w.hop_particle.size();
        if (members < 2) continue;
        for (std::size_t a = 0; a < members; ++a)
            for (std::size_t b = 0; b < members; ++b) {
                const Vec<Dim> ga = Eigen::Map<const Vec<Dim>>(w.hop_gradient.data() + a * Dim);
                const Vec<Dim> gb = Eigen::Map<const Vec<Dim>>(w.hop_gradient.data() + b * Dim);
                const Mat<Dim> block = -coefficient * ga * gb.transpose();
                sink.add(Output::Force, Block::Position, w.hop_particle[a], w.hop_particle[b], block.data());
            }
    }
}

/// The product owner-computes in two passes: density changes dn_i (hence dG_i = beta_i V*'' dn_i),
/// then each particle's force and dE/dT changes from its own row.
template <int Dim>
void apply_product(const BondFunctions& f, const PairGeometry& g, const ConservativeWorkspace& cw,
                   ConservativeJacobianWorkspace& w, const double* dx, const double* dT, double* dF, double* dg) {
    const int n = g.particles;
    const double kernel_radius = f.kernel.radius();
    w.density_change.resize(n);
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        double dn = 0.0;
        for (std::int64_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
            const double r = g.distance[e];
            if (!(r < kernel_radius)) continue;
            const int j = g.neighbors[e];
            const double* d = g.displacement + e * Dim;
            double dr = 0.0;
            for (int a = 0; a < Dim; ++a) dr += d[a] * (dx[std::int64_t(j) * Dim + a] - dx[std::int64_t(i) * Dim + a]);
            dn += f.kernel.evaluate(r).first * dr / r;
        }
        w.density_change[i] = (1.0 - cw.alpha[i].value) * cw.embed[i].second * dn;  // dG_i
    }
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        Vec<Dim> force = Vec<Dim>::Zero();
        double gradient = -cw.alpha[i].second * cw.embed[i].value * dT[i];
        for (std::int64_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
            const double r = g.distance[e];
            if (!(r < g.range)) continue;
            const int j = g.neighbors[e];
            const BondDerivatives d = f.at(r, cw, i, j);
            const Vec<Dim> unit = Eigen::Map<const Vec<Dim>>(g.displacement + e * Dim) / r;
            const Vec<Dim> dd = Eigen::Map<const Vec<Dim>>(dx + std::int64_t(j) * Dim) -
                                Eigen::Map<const Vec<Dim>>(dx + std::int64_t(i) * Dim);
            const double dr = unit.dot(dd);
            const double dc = d.d2 * dr + (w.density_change[i] + w.density_change[j]) * d.kernel_slope +
                              d.q_i * dT[i] + d.q_j * dT[j];
            force += dc * unit + (d.d1 / r) * (dd - unit * dr);
            gradient += d.q_i * dr + d.tt_ii * dT[i] + d.tt_ij * dT[j];
        }
        Eigen::Map<Vec<Dim>>(dF + std::int64_t(i) * Dim) += force;
        dg[i] += gradient;
    }
}

void check_evaluated(const PairGeometry& pairs, const ConservativeWorkspace& work, int dim) {
    require(pairs.dim == dim, "conservative potential: the pair geometry has the wrong dimension");
    require(static_cast<int>(work.alpha.size()) == pairs.particles,
            "conservative potential: derivatives need an evaluation at the same state first");
}

}  // namespace

void ConservativePotential::add_jacobian(const PairGeometry& pairs, const ConservativeWorkspace& work,
                                         ConservativeJacobianWorkspace& scratch, JacobianSink& sink) const {
    check_evaluated(pairs, work, dim_);
    const BondFunctions f{pair_, kernel_};
    if (dim_ == 2)
        add_blocks<2>(f, pairs, work, scratch, sink);
    else
        add_blocks<3>(f, pairs, work, scratch, sink);
}

void ConservativePotential::apply_jacobian(const PairGeometry& pairs, const ConservativeWorkspace& work,
                                           ConservativeJacobianWorkspace& scratch, const double* dx, const double* dT,
                                           double* dF, double* dg) const {
    check_evaluated(pairs, work, dim_);
    const BondFunctions f{pair_, kernel_};
    if (dim_ == 2)
        apply_product<2>(f, pairs, work, scratch, dx, dT, dF, dg);
    else
        apply_product<3>(f, pairs, work, scratch, dx, dT, dF, dg);
}

void ConservativePotential::add_jacobian(const Box& box, const NeighborList& neighbors, const ConstMatrixRef& x,
                                         const ConstVectorRef& T, JacobianSink& sink) const {
    PairGeometryBuffer geometry;
    geometry.build(box, neighbors, x, cutoff());
    ConservativeWorkspace work;
    Matrix forces = Matrix::Zero(dim_, x.cols());
    Vector gradient = Vector::Zero(x.cols());
    const Vector temperatures = T;
    evaluate(geometry.view(), temperatures.data(), work, forces.data(), gradient.data());
    ConservativeJacobianWorkspace scratch;
    add_jacobian(geometry.view(), work, scratch, sink);
}

void ConservativePotential::apply_jacobian(const Box& box, const NeighborList& neighbors, const ConstMatrixRef& x,
                                           const ConstVectorRef& T, const ConstMatrixRef& dx,
                                           const ConstVectorRef& dT, Matrix& dF, Vector& dg) const {
    const int n_particles = static_cast<int>(x.cols());
    require(dx.rows() == dim_ && dx.cols() == n_particles && dT.size() == n_particles,
            "apply_jacobian: direction sizes do not match the particles");
    PairGeometryBuffer geometry;
    geometry.build(box, neighbors, x, cutoff());
    ConservativeWorkspace work;
    Matrix forces = Matrix::Zero(dim_, n_particles);
    Vector gradient = Vector::Zero(n_particles);
    const Vector temperatures = T;
    evaluate(geometry.view(), temperatures.data(), work, forces.data(), gradient.data());
    const Matrix direction = dx;
    const Vector direction_T = dT;
    dF.setZero(dim_, n_particles);
    dg.setZero(n_particles);
    ConservativeJacobianWorkspace scratch;
    apply_jacobian(geometry.view(), work, scratch, direction.data(), direction_T.data(), dF.data(), dg.data());
}

}  // namespace mesotherm
