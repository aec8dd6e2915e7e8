#include "mesotherm/physics/conservative_potential.hpp"

#include <algorithm>
#include <cmath>

#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 3, 3>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 3, 1>;

const PotentialParams& validated(const PotentialParams& params) {
    params.validate();
    return params;
}

int checked_dim(int dim) {
    require(dim == 2 || dim == 3, "conservative potential needs dimension 2 or 3, got " + std::to_string(dim));
    return dim;
}

}  // namespace

/// One interacting pair within the largest cutoff: unit vector e = (x_j - x_i)/r.
struct ConservativePotential::Bond {
    int i, j;
    SmallVector e;
    double r;
    PairTerms pair;
    KernelValue kernel;
};

/// Per-particle factors: alpha(T), s(T), density and V*(n).
struct ConservativePotential::ParticleState {
    TemperatureFactor alpha, s;
    double n = 0.0;
    EmbeddingValue embed;
};

struct ConservativePotential::Workspace {
    std::vector<Bond> bonds;
    std::vector<ParticleState> particles;
};

ConservativePotential::ConservativePotential(const PotentialParams& params, int dim)
    : params_(validated(params)), dim_(checked_dim(dim)), pair_(params_), kernel_(params_, dim_),
      many_(params_, dim_, kernel_.exponent(), kernel_.reference_density()) {}

double ConservativePotential::cutoff() const { return std::max(pair_.cutoff(), kernel_.radius()); }

void ConservativePotential::prepare(const Box& box, const NeighborList& neighbors, const ConstMatrixRef& x,
                                    const ConstVectorRef& T, Workspace& work) const {
    const int n_particles = static_cast<int>(x.cols());
    require(box.dim == dim_ && x.rows() == dim_,
            "conservative potential built for dimension " + std::to_string(dim_) + " got positions with " +
                std::to_string(x.rows()) + " rows in a box of dimension " + std::to_string(box.dim));
    require(T.size() == n_particles, "conservative potential: " + std::to_string(T.size()) +
                                         " temperatures for " + std::to_string(n_particles) + " particles");
    require(neighbors.cutoff() + 1e-12 >= cutoff(),
            "neighbour list cutoff " + std::to_string(neighbors.cutoff()) +
                " is shorter than the potential's range " + std::to_string(cutoff()));
    const double range = cutoff();
    work.bonds.clear();
    work.particles.assign(static_cast<std::size_t>(n_particles), ParticleState{});
    for (const NeighborPair& p : neighbors.pairs()) {
        const Vec3 d = box.displacement(x.col(p.i).data(), x.col(p.j).data());
        // Entries past dim are zero (Box::displacement), so the full 3-norm is the distance.
        const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (r >= range) continue;
        require(r > 0.0, "particles " + std::to_string(p.i) + " and " + std::to_string(p.j) + " coincide");
        SmallVector e(dim_);
        for (int c = 0; c < dim_; ++c) e[c] = d[c] / r;
        Bond bond{p.i, p.j, e, r, pair_.terms(r), kernel_.evaluate(r)};
        work.particles[p.i].n += bond.kernel.value;
        work.particles[p.j].n += bond.kernel.value;
        work.bonds.push_back(bond);
    }
    for (int i = 0; i < n_particles; ++i) {
        ParticleState& state = work.particles[i];
        state.alpha = pair_weight(params_, T[i]);
        state.s = attraction_scale(params_, T[i]);
        state.embed = many_.evaluate(state.n);
    }
}

void ConservativePotential::evaluate(const Box& box, const NeighborList& neighbors, const ConstMatrixRef& x,
                                     const ConstVectorRef& T, PotentialEvaluation& out) const {
    Workspace work;
    prepare(box, neighbors, x, T, work);
    const int n_particles = static_cast<int>(x.cols());
    out = PotentialEvaluation{};
    out.forces.setZero(dim_, n_particles);
    out.energy_gradient_T.setZero(n_particles);
    out.particle_energy.setZero(n_particles);
    out.density.setZero(n_particles);

    for (int i = 0; i < n_particles; ++i) {
        const ParticleState& p = work.particles[i];
        const double beta = 1.0 - p.alpha.value;
        out.density[i] = p.n;
        out.particle_energy[i] = beta * p.embed.value;
        out.energy_many += beta * p.embed.value;
        out.energy_many_unweighted += p.embed.value;
        out.energy_gradient_T[i] = -p.alpha.first * p.embed.value;  // d beta/dT = -d alpha/dT
    }
    for (const Bond& b : work.bonds) {
        const ParticleState& pi = work.particles[b.i];
        const ParticleState& pj = work.particles[b.j];
        const double s_mean = 0.5 * (pi.s.value + pj.s.value);
        const double w = 0.5 * (pi.alpha.value + pj.alpha.value);
        const double phi = b.pair.energy(s_mean);
        out.particle_energy[b.i] += 0.5 * pi.alpha.value * phi;
        out.particle_energy[b.j] += 0.5 * pj.alpha.value * phi;
        out.energy_pair += w * phi;
        out.energy_pair_unweighted += phi;
        // Radial derivative dE/dr of this bond: pair part plus eq. (9) with the beta weights.
        const double embed_sum = (1.0 - pi.alpha.value) * pi.embed.first + (1.0 - pj.alpha.value) * pj.embed.first;
        const double c = w * b.pair.first(s_mean) + embed_sum * b.kernel.first;
        out.forces.col(b.i) += c * b.e;
        out.forces.col(b.j) -= c * b.e;
        out.energy_gradient_T[b.i] += 0.5 * pi.alpha.first * phi - 0.5 * w * pi.s.first * b.pair.attraction;
        out.energy_gradient_T[b.j] += 0.5 * pj.alpha.first * phi - 0.5 * w * pj.s.first * b.pair.attraction;
    }
    out.energy = out.energy_pair + out.energy_many;
}

PotentialEvaluation ConservativePotential::evaluate(const Box& box, const NeighborList& neighbors,
                                                    const ConstMatrixRef& x, const ConstVectorRef& T) const {
    PotentialEvaluation out;
    evaluate(box, neighbors, x, T, out);
    return out;
}

/// Second derivatives of one bond's energy w_ij phi_ij + (beta_i V*_i + beta_j V*_j)|_bond.
struct ConservativePotential::BondDerivatives {
    double d1;      ///< dE/dr at fixed n in V*' (the force magnitude c)
    double d2;      ///< d2E/dr2 at fixed n in V*'
    double q_i;     ///< d(dE/dr)/dT_i; F_i = c e gives dF_i/dT_i = q_i e, dg_i/dx_i = -q_i e^T
    double q_j;     ///< d(dE/dr)/dT_j
    double tt_ii;   ///< this bond's share of d2E/dT_i^2
    double tt_jj;   ///< this bond's share of d2E/dT_j^2
    double tt_ij;   ///< d2E/dT_i dT_j
};

ConservativePotential::BondDerivatives ConservativePotential::differentiate(const Bond& b, const ParticleState& pi,
                                                                            const ParticleState& pj) {
    const double s_mean = 0.5 * (pi.s.value + pj.s.value);
    const double w = 0.5 * (pi.alpha.value + pj.alpha.value);
    const double embed_sum = (1.0 - pi.alpha.value) * pi.embed.first + (1.0 - pj.alpha.value) * pj.embed.first;
    const double phi = b.pair.energy(s_mean);
    const double dphi = b.pair.first(s_mean);
    const double A = b.pair.attraction;
    BondDerivatives d;
    d.d1 = w * dphi + embed_sum * b.kernel.first;
    d.d2 = w * b.pair.second(s_mean) + embed_sum * b.kernel.second;
    d.q_i = 0.5 * pi.alpha.first * dphi - 0.5 * w * pi.s.first * b.pair.d_attraction -
            pi.alpha.first * pi.embed.first * b.kernel.first;
    d.q_j = 0.5 * pj.alpha.first * dphi - 0.5 * w * pj.s.first * b.pair.d_attraction -
            pj.alpha.first * pj.embed.first * b.kernel.first;
    d.tt_ii = 0.5 * pi.alpha.second * phi - 0.5 * pi.alpha.first * pi.s.first * A - 0.5 * w * pi.s.second * A;
    d.tt_jj = 0.5 * pj.alpha.second * phi - 0.5 * pj.alpha.first * pj.s.first * A - 0.5 * w * pj.s.second * A;
    d.tt_ij = -0.25 * A * (pi.alpha.first * pj.s.first + pj.alpha.first * pi.s.first);
    return d;
}

void ConservativePotential::add_jacobian(const Box& box, const NeighborList& neighbors, const ConstMatrixRef& x,
                                         const ConstVectorRef& T, JacobianSink& sink) const {
    Workspace work;
    prepare(box, neighbors, x, T, work);
    const int n_particles = static_cast<int>(x.cols());
    const SmallMatrix identity = SmallMatrix::Identity(dim_, dim_);
    std::vector<double> tt_diagonal(static_cast<std::size_t>(n_particles), 0.0);
    for (int i = 0; i < n_particles; ++i) {
        const ParticleState& p = work.particles[i];
        tt_diagonal[i] = -p.alpha.second * p.embed.value;  // beta'' V*
    }

    // Gradients of each n_k for the two-hop term beta_k V*''(n_k) grad n_k grad n_k^T.
    std::vector<std::vector<std::pair<int, SmallVector>>> density_gradient(static_cast<std::size_t>(n_particles));
    for (int k = 0; k < n_particles; ++k) density_gradient[k].emplace_back(k, SmallVector::Zero(dim_));

    for (const Bond& b : work.bonds) {
        const BondDerivatives d = differentiate(b, work.particles[b.i], work.particles[b.j]);

        // Radial part: d2E/dx_i2 = U'' e e^T + (U'/r)(I - e e^T) with n fixed in V*'.
        const SmallMatrix eet = b.e * b.e.transpose();
        const SmallMatrix hessian = d.d2 * eet + (d.d1 / b.r) * (identity - eet);
        const SmallMatrix minus_hessian = -hessian;
        sink.add(Output::Force, Block::Position, b.i, b.i, minus_hessian.data());
        sink.add(Output::Force, Block::Position, b.j, b.j, minus_hessian.data());
        sink.add(Output::Force, Block::Position, b.i, b.j, hessian.data());
        sink.add(Output::Force, Block::Position, b.j, b.i, hessian.data());

        const SmallVector fq_i = d.q_i * b.e, fq_j = d.q_j * b.e;
        const SmallVector mfq_i = -fq_i, mfq_j = -fq_j;
        sink.add(Output::Force, Block::Temperature, b.i, b.i, fq_i.data());
        sink.add(Output::Force, Block::Temperature, b.i, b.j, fq_j.data());
        sink.add(Output::Force, Block::Temperature, b.j, b.i, mfq_i.data());
        sink.add(Output::Force, Block::Temperature, b.j, b.j, mfq_j.data());
        sink.add(Output::TemperatureGradient, Block::Position, b.i, b.i, mfq_i.data());
        sink.add(Output::TemperatureGradient, Block::Position, b.i, b.j, fq_i.data());
        sink.add(Output::TemperatureGradient, Block::Position, b.j, b.i, mfq_j.data());
        sink.add(Output::TemperatureGradient, Block::Position, b.j, b.j, fq_j.data());

        tt_diagonal[b.i] += d.tt_ii;
        tt_diagonal[b.j] += d.tt_jj;
        if (d.tt_ij != 0.0) {
            sink.add(Output::TemperatureGradient, Block::Temperature, b.i, b.j, &d.tt_ij);
            sink.add(Output::TemperatureGradient, Block::Temperature, b.j, b.i, &d.tt_ij);
        }

        if (b.kernel.first != 0.0) {
            const SmallVector g = b.kernel.first * b.e;  // d n_i / d x_j = K' e; d n_j / d x_i = -K' e
            density_gradient[b.i].front().second -= g;
            density_gradient[b.i].emplace_back(b.j, g);
            density_gradient[b.j].front().second += g;
            density_gradient[b.j].emplace_back(b.i, -g);
        }
    }
    for (int i = 0; i < n_particles; ++i)
        if (tt_diagonal[i] != 0.0) sink.add(Output::TemperatureGradient, Block::Temperature, i, i, &tt_diagonal[i]);

    // Two-hop: every pair of particles that both move n_k.
    for (int k = 0; k < n_particles; ++k) {
        const ParticleState& p = work.particles[k];
        const double coefficient = (1.0 - p.alpha.value) * p.embed.second;
        if (coefficient == 0.0) continue;
        const auto& entries = density_gradient[k];
        if (entries.size() < 2) continue;
        for (const auto& [a, ga] : entries)
            for (const auto& [b, gb] : entries) {
                const SmallMatrix block = -coefficient * ga * gb.transpose();
                sink.add(Output::Force, Block::Position, a, b, block.data());
            }
    }
}

void ConservativePotential::apply_jacobian(const Box& box, const NeighborList& neighbors, const ConstMatrixRef& x,
                                           const ConstVectorRef& T, const ConstMatrixRef& dx,
                                           const ConstVectorRef& dT, Matrix& dF, Vector& dg) const {
    Workspace work;
    prepare(box, neighbors, x, T, work);
    const int n_particles = static_cast<int>(x.cols());
    require(dx.rows() == dim_ && dx.cols() == n_particles && dT.size() == n_particles,
            "apply_jacobian: direction sizes do not match the particles");
    dF.setZero(dim_, n_particles);
    dg.setZero(n_particles);
    // Each bond's length change, and through it every density change: the two-hop terms
    // enter as dG_k = beta_k V*''(n_k) dn_k, so the product costs two passes over the bonds.
    std::vector<double> bond_dr(work.bonds.size());
    Vector dn = Vector::Zero(n_particles);
    for (std::size_t m = 0; m < work.bonds.size(); ++m) {
        const Bond& b = work.bonds[m];
        bond_dr[m] = b.e.dot(dx.col(b.j) - dx.col(b.i));
        dn[b.i] += b.kernel.first * bond_dr[m];
        dn[b.j] += b.kernel.first * bond_dr[m];
    }
    for (int i = 0; i < n_particles; ++i) {
        const ParticleState& p = work.particles[i];
        dg[i] = -p.alpha.second * p.embed.value * dT[i];
        dn[i] *= (1.0 - p.alpha.value) * p.embed.second;  // now dG_i
    }
    for (std::size_t m = 0; m < work.bonds.size(); ++m) {
        const Bond& b = work.bonds[m];
        const BondDerivatives d = differentiate(b, work.particles[b.i], work.particles[b.j]);
        const double dr = bond_dr[m];
        const SmallVector dd = dx.col(b.j) - dx.col(b.i);
        const double dc = d.d2 * dr + (dn[b.i] + dn[b.j]) * b.kernel.first + d.q_i * dT[b.i] + d.q_j * dT[b.j];
        const SmallVector change = dc * b.e + (d.d1 / b.r) * (dd - b.e * dr);
        dF.col(b.i) += change;
        dF.col(b.j) -= change;
        dg[b.i] += d.q_i * dr + d.tt_ii * dT[b.i] + d.tt_ij * dT[b.j];
        dg[b.j] += d.q_j * dr + d.tt_jj * dT[b.j] + d.tt_ij * dT[b.i];
    }
}

}  // namespace mesotherm
