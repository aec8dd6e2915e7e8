#include "mesotherm/physics/particle_energy_jacobian.hpp"

#include "mesotherm/physics/mixing.hpp"
#include "mesotherm/physics/pair_potential.hpp"

namespace mesotherm {

ParticleEnergyJacobian particle_energy_jacobian(const ConservativePotential& potential, const Box& box,
                                                const NeighborList& neighbors, const ConstMatrixRef& x,
                                                const ConstVectorRef& T, const PotentialEvaluation& evaluation) {
    const int dim = static_cast<int>(x.rows());
    const int n = static_cast<int>(x.cols());
    const PotentialParams& params = potential.params();
    const double pair_range = potential.pair().cutoff();
    const double kernel_range = potential.kernel().radius();

    std::vector<TemperatureFactor> scale(n);
    for (int i = 0; i < n; ++i) scale[i] = attraction_scale(params, T[i]);

    ParticleEnergyJacobian jac;
    const auto& offsets = neighbors.full_offsets();
    const auto& indices = neighbors.full_indices();
    jac.offsets.assign(n + 1, 0);
    for (int i = 0; i < n; ++i) jac.offsets[i + 1] = jac.offsets[i] + 1 + (offsets[i + 1] - offsets[i]);
    jac.particle.resize(jac.offsets[n]);
    jac.d_position = Matrix::Zero(dim, jac.offsets[n]);
    jac.d_temperature = Vector::Zero(jac.offsets[n]);

    for (int i = 0; i < n; ++i) {
        const TemperatureFactor alpha = pair_weight(params, T[i]);
        const EmbeddingValue embedding = potential.many_body().evaluate(evaluation.density[i]);
        const std::int64_t self = jac.offsets[i];
        jac.particle[self] = i;
        double pair_sum = 0.0;
        std::int64_t entry = self + 1;
        for (std::int64_t k = offsets[i]; k < offsets[i + 1]; ++k, ++entry) {
            const int j = indices[k];
            jac.particle[entry] = j;
            const Vec3 d = box.displacement(x.col(i).data(), x.col(j).data());
            const double r = d.norm();
            if (r >= pair_range && r >= kernel_range) continue;
            const Vec3 unit = d / r;
            double radial = 0.0;  // de_i / dr_ij
            if (r < pair_range) {
                const PairTerms terms = potential.pair().terms(r);
                const double s_bond = 0.5 * (scale[i].value + scale[j].value);
                pair_sum += terms.energy(s_bond);
                radial += 0.5 * alpha.value * terms.first(s_bond);
                // d phi / d s_bond = -A; d s_bond / dT = s'/2.
                const double per_scale = -0.5 * alpha.value * terms.attraction * 0.5;
                jac.d_temperature[entry] += per_scale * scale[j].first;
                jac.d_temperature[self] += per_scale * scale[i].first;
            }
            if (r < kernel_range) {
                radial += (1.0 - alpha.value) * embedding.first * potential.kernel().evaluate(r).first;
            }
            jac.d_position.col(entry) += radial * unit.head(dim);
            jac.d_position.col(self) -= radial * unit.head(dim);
        }
        jac.d_temperature[self] += alpha.first * 0.5 * pair_sum - alpha.first * embedding.value;
    }
    return jac;
}

}  // namespace mesotherm
