#include "mesotherm/physics/particle_energy_jacobian.hpp"

#include "mesotherm/error.hpp"
#include "mesotherm/physics/mixing.hpp"
#include "mesotherm/physics/pair_potential.hpp"
#include "core/threading.hpp"

namespace mesotherm {

void particle_energy_jacobian(const ConservativePotential& potential, const PairGeometry& pairs,
                              const ConservativeWorkspace& work, ParticleEnergyJacobian& jac) {
    const int dim = pairs.dim;
    const int n = pairs.particles;
    require(static_cast<int>(work.alpha.size()) == n,
            "particle energy Jacobian: needs an evaluation of the potential at the same state");
    const double pair_range = potential.pair().cutoff();
    const double kernel_range = potential.kernel().radius();
    const auto in_range = [&](std::int64_t k) { return pairs.distance[k] < pair_range || pairs.distance[k] < kernel_range; };
    // Entries of particle i: itself, then the neighbours that e_i depends on (the list without its skin).
    jac.offsets.resize(n + 1);
    jac.offsets[0] = 0;
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        std::int64_t count = 1;
        for (std::int64_t k = pairs.offsets[i]; k < pairs.offsets[i + 1]; ++k) count += in_range(k);
        jac.offsets[i + 1] = count;
    }
    for (int i = 0; i < n; ++i) jac.offsets[i + 1] += jac.offsets[i];
    const std::int64_t entries = jac.offsets[n];
    jac.particle.resize(entries);
    if (jac.d_position.rows() != dim || jac.d_position.cols() != entries) jac.d_position.resize(dim, entries);
    if (jac.d_temperature.size() != entries) jac.d_temperature.resize(entries);
    jac.d_position.setZero();
    jac.d_temperature.setZero();

#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        const TemperatureFactor alpha = work.alpha[i];
        const EmbeddingValue embedding = work.embed[i];
        const std::int64_t self = jac.offsets[i];
        jac.particle[self] = i;
        double pair_sum = 0.0;
        std::int64_t entry = self;
        for (std::int64_t k = pairs.offsets[i]; k < pairs.offsets[i + 1]; ++k) {
            if (!in_range(k)) continue;
            const int j = pairs.neighbors[k];
            jac.particle[++entry] = j;
            const double r = pairs.distance[k];
            double radial = 0.0;  // de_i / dr_ij
            if (r < pair_range) {
                const PairTerms terms = potential.pair().terms(r);
                const double s_bond = 0.5 * (work.scale[i].value + work.scale[j].value);
                pair_sum += terms.energy(s_bond);
                radial += 0.5 * alpha.value * terms.first(s_bond);
                // d phi / d s_bond = -A; d s_bond / dT = s'/2.
                const double per_scale = -0.5 * alpha.value * terms.attraction * 0.5;
                jac.d_temperature[entry] += per_scale * work.scale[j].first;
                jac.d_temperature[self] += per_scale * work.scale[i].first;
            }
            if (r < kernel_range) radial += (1.0 - alpha.value) * embedding.first * potential.kernel().evaluate(r).first;
            for (int a = 0; a < dim; ++a) {
                const double unit = pairs.displacement[k * dim + a] / r;
                jac.d_position(a, entry) += radial * unit;
                jac.d_position(a, self) -= radial * unit;
            }
        }
        jac.d_temperature[self] += alpha.first * 0.5 * pair_sum - alpha.first * embedding.value;
    }
}

ParticleEnergyJacobian particle_energy_jacobian(const ConservativePotential& potential, const Box& box,
                                                const NeighborList& neighbors, const ConstMatrixRef& x,
                                                const ConstVectorRef& T, const PotentialEvaluation& /*evaluation*/) {
    PairGeometryBuffer geometry;
    geometry.build(box, neighbors, x, potential.cutoff());
    ConservativeWorkspace work;
    Matrix forces = Matrix::Zero(x.rows(), x.cols());
    Vector gradient = Vector::Zero(x.cols());
    const Vector temperatures = T;
    potential.evaluate(geometry.view(), temperatures.data(), work, forces.data(), gradient.data());
    ParticleEnergyJacobian jac;
    particle_energy_jacobian(potential, geometry.view(), work, jac);
    return jac;
}

}  // namespace mesotherm
