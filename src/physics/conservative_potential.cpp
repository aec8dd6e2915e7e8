#include "mesotherm/physics/conservative_potential.hpp"

#include <algorithm>
#include <cmath>

#include "mesotherm/error.hpp"
#include "mesotherm/pair_geometry.hpp"
#include "core/threading.hpp"

namespace mesotherm {
namespace {

const PotentialParams& validated(const PotentialParams& params) {
    params.validate();
    return params;
}

int checked_dim(int dim) {
    require(dim == 2 || dim == 3, "conservative potential needs dimension 2 or 3, got " + std::to_string(dim));
    return dim;
}

}  // namespace

ConservativePotential::ConservativePotential(const PotentialParams& params, int dim)
    : params_(validated(params)), dim_(checked_dim(dim)), pair_(params_), kernel_(params_, dim_),
      many_(params_, dim_, kernel_.exponent(), kernel_.reference_density()) {}

double ConservativePotential::cutoff() const { return std::max(pair_.cutoff(), kernel_.radius()); }

namespace {

/// Owner-computes kernel for a fixed dimension: every particle gathers its own density, energy
/// share, dE/dT and force from its full neighbour row, so any thread count gives the same bits.
template <int Dim>
void evaluate_kernel(const PotentialParams& params, const PairPotential& pair, const DensityKernel& kernel,
                     const ManyBodyEnergy& many, const PairGeometry& g, const double* T,
                     ConservativeWorkspace& w, double* force, double* temperature_gradient) {
    const int n = g.particles;
    const double pair_cutoff = pair.cutoff();
    const double kernel_radius = kernel.radius();
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        w.alpha[i] = pair_weight(params, T[i], i);
        w.scale[i] = attraction_scale(params, T[i]);
        double density = 0.0;
        for (std::int64_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
            const double r = g.distance[e];
            if (r < kernel_radius) density += kernel.evaluate(r).value;
        }
        w.density[i] = density;
        w.embed[i] = many.evaluate(density);
        w.embed_slope[i] = (1.0 - w.alpha[i].value) * w.embed[i].first;
    }
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        const TemperatureFactor alpha_i = w.alpha[i];
        const TemperatureFactor s_i = w.scale[i];
        const double fp_i = w.embed_slope[i];
        double f[Dim] = {};
        double pair_share = 0.0, gradient_pair = 0.0;
        for (std::int64_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
            const double r = g.distance[e];
            if (r >= g.range) continue;
            const int j = g.neighbors[e];
            double c = 0.0;
            if (r < pair_cutoff) {
                const PairTerms terms = pair.terms(r);
                const double s_mean = 0.5 * (s_i.value + w.scale[j].value);
                const double weight = 0.5 * (alpha_i.value + w.alpha[j].value);
                const double phi = terms.energy(s_mean);
                c += weight * terms.first(s_mean);
                pair_share += 0.5 * phi;
                gradient_pair += 0.5 * alpha_i.first * phi - 0.5 * weight * s_i.first * terms.attraction;
            }
            if (r < kernel_radius) c += (fp_i + w.embed_slope[j]) * kernel.evaluate(r).first;
            const double c_over_r = c / r;
            const double* d = g.displacement + e * Dim;
            for (int a = 0; a < Dim; ++a) f[a] += c_over_r * d[a];
        }
        for (int a = 0; a < Dim; ++a) force[std::int64_t(i) * Dim + a] += f[a];
        const double many_i = w.embed[i].value;
        w.pair_share[i] = pair_share;
        w.particle_energy[i] = alpha_i.value * pair_share + (1.0 - alpha_i.value) * many_i;
        temperature_gradient[i] += gradient_pair - alpha_i.first * many_i;  // d beta/dT = -d alpha/dT
    }
}

}  // namespace

void ConservativeWorkspace::resize(int particles) {
    alpha.resize(particles);
    scale.resize(particles);
    embed.resize(particles);
    embed_slope.resize(particles);
    density.resize(particles);
    pair_share.resize(particles);
    particle_energy.resize(particles);
}

double ConservativeWorkspace::energy() const { return energy(static_cast<int>(particle_energy.size())); }

double ConservativeWorkspace::energy(int first) const {
    double total = 0.0;
    for (int i = 0; i < first; ++i) total += particle_energy[i];
    return total;
}

void ConservativePotential::evaluate(const PairGeometry& pairs, const double* T, ConservativeWorkspace& work,
                                     double* force, double* temperature_gradient) const {
    if (pairs.dim != dim_) {
        throw Error("conservative potential built for dimension " + std::to_string(dim_) +
                    " got pairs of dimension " + std::to_string(pairs.dim));
    }
    require(pairs.range + 1e-12 >= cutoff(), "conservative potential: the pair geometry's range is shorter "
                                             "than the potential's");
    require_that(params_.particle_Tm.empty() || params_.particle_Tm.size() == std::size_t(pairs.particles), [&] {
        return "conservative potential: particle_Tm has " + std::to_string(params_.particle_Tm.size()) +
               " entries for " + std::to_string(pairs.particles) + " particles";
    });
    work.resize(pairs.particles);
    if (dim_ == 2)
        evaluate_kernel<2>(params_, pair_, kernel_, many_, pairs, T, work, force, temperature_gradient);
    else
        evaluate_kernel<3>(params_, pair_, kernel_, many_, pairs, T, work, force, temperature_gradient);
}

void ConservativePotential::evaluate(const Box& box, const NeighborList& neighbors, const ConstMatrixRef& x,
                                     const ConstVectorRef& T, PotentialEvaluation& out) const {
    const int n_particles = static_cast<int>(x.cols());
    require(box.dim == dim_ && x.rows() == dim_,
            "conservative potential built for dimension " + std::to_string(dim_) + " got positions with " +
                std::to_string(x.rows()) + " rows in a box of dimension " + std::to_string(box.dim));
    require(T.size() == n_particles, "conservative potential: " + std::to_string(T.size()) +
                                         " temperatures for " + std::to_string(n_particles) + " particles");
    require(neighbors.cutoff() + 1e-12 >= cutoff(),
            "neighbour list cutoff " + std::to_string(neighbors.cutoff()) +
                " is shorter than the potential's range " + std::to_string(cutoff()));
    PairGeometryBuffer geometry;
    geometry.build(box, neighbors, x, cutoff());
    ConservativeWorkspace work;
    const Vector temperatures = T;
    out = PotentialEvaluation{};
    out.forces.setZero(dim_, n_particles);
    out.energy_gradient_T.setZero(n_particles);
    evaluate(geometry.view(), temperatures.data(), work, out.forces.data(), out.energy_gradient_T.data());
    out.particle_energy = Eigen::Map<const Vector>(work.particle_energy.data(), n_particles);
    out.density = Eigen::Map<const Vector>(work.density.data(), n_particles);
    for (int i = 0; i < n_particles; ++i) {
        const double alpha = work.alpha[i].value;
        out.energy_pair += alpha * work.pair_share[i];
        out.energy_pair_unweighted += work.pair_share[i];
        out.energy_many += (1.0 - alpha) * work.embed[i].value;
        out.energy_many_unweighted += work.embed[i].value;
    }
    out.energy = out.energy_pair + out.energy_many;
}

PotentialEvaluation ConservativePotential::evaluate(const Box& box, const NeighborList& neighbors,
                                                    const ConstMatrixRef& x, const ConstVectorRef& T) const {
    PotentialEvaluation out;
    evaluate(box, neighbors, x, T, out);
    return out;
}

}  // namespace mesotherm
