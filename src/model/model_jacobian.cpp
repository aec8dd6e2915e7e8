// The model's Jacobian: a fixed two-hop pattern and a sink that scatters physics blocks into it.

#include <algorithm>
#include <cmath>
#include <cstring>

#include "mesotherm/error.hpp"
#include "mesotherm/physics/particle_energy_jacobian.hpp"
#include "model/model_impl.hpp"

namespace mesotherm {
namespace {

/// Particles within two neighbour-list hops of each particle (itself included), sorted.
std::vector<std::vector<int>> two_hop_neighbourhoods(const NeighborList& list, int n) {
    const auto& off = list.full_offsets();
    const auto& idx = list.full_indices();
    std::vector<std::vector<int>> hood(n);
    for (int i = 0; i < n; ++i) {
        std::vector<int>& h = hood[i];
        h.push_back(i);
        for (std::int64_t a = off[i]; a < off[i + 1]; ++a) {
            const int j = idx[a];
            h.push_back(j);
            for (std::int64_t b = off[j]; b < off[j + 1]; ++b) h.push_back(idx[b]);
        }
        std::sort(h.begin(), h.end());
        h.erase(std::unique(h.begin(), h.end()), h.end());
    }
    return hood;
}

/// Scales physics blocks into rows of d y'/d y: Force rows by 1/m_i into v_i, Heat rows by
/// 1/c_i into T_i, TemperatureGradient rows (consistent closure) by -P_i/c_i^2 into T_i.
/// A zero scale drops the row (held particles, or an output the requested part excludes).
class ScatterSink final : public JacobianSink {
public:
    ScatterSink(const StateLayout& layout, CsrMatrix& jac) : layout_(layout), jac_(jac) {}

    Vector force_scale, heat_scale, gradient_scale;

    void add(Output out, Block var, int i, int j, const double* block) override {
        const Vector& scale = out == Output::Force ? force_scale : out == Output::Heat ? heat_scale : gradient_scale;
        if (scale.size() == 0 || scale[i] == 0.0) return;
        const int rows = out == Output::Force ? layout_.dim : 1;
        const int cols = var == Block::Temperature ? 1 : layout_.dim;
        const Block row_block = out == Output::Force ? Block::Velocity : Block::Temperature;
        for (int c = 0; c < cols; ++c) {
            const std::int64_t col = layout_.index(var, j, c);
            for (int r = 0; r < rows; ++r) {
                const double value = block[c * rows + r];
                if (value == 0.0) continue;
                const std::int64_t row = layout_.index(row_block, i, r);
                const std::int64_t k = jac_.find(row, col);
                if (k < 0) {
                    throw Error("model: Jacobian entry (" + std::to_string(row) + ", " + std::to_string(col) +
                                ") lies outside the two-hop pattern");
                }
                jac_.values[k] += scale[i] * value;
            }
        }
    }

private:
    const StateLayout& layout_;
    CsrMatrix& jac_;
};

}  // namespace

void Model::Impl::rebuild_pattern() {
    const int n = layout.particles, dim = layout.dim;
    const auto hood = two_hop_neighbourhoods(neighbors, n);
    pattern = CsrMatrix{};
    pattern.rows = pattern.cols = layout.size();
    pattern.row_start.assign(1, 0);
    pattern.row_start.reserve(layout.size() + 1);
    // x rows: dx_i/dt = v_i only.
    for (int i = 0; i < n; ++i)
        for (int a = 0; a < dim; ++a) {
            pattern.col_index.push_back(layout.index(Block::Velocity, i, a));
            pattern.row_start.push_back(pattern.nonzeros());
        }
    // v and T rows: every variable of every particle within two hops, in column order.
    auto add_full_row = [&](int i) {
        for (Block b : {Block::Position, Block::Velocity, Block::Temperature})
            for (int j : hood[i])
                for (int c = 0; c < (b == Block::Temperature ? 1 : dim); ++c)
                    pattern.col_index.push_back(layout.index(b, j, c));
        pattern.row_start.push_back(pattern.nonzeros());
    };
    for (int i = 0; i < n; ++i)
        for (int a = 0; a < dim; ++a) add_full_row(i);
    for (int i = 0; i < n; ++i) add_full_row(i);
    pattern.values.assign(pattern.nonzeros(), 0.0);
    pattern_built_at = neighbors.build_count();
}

const CsrMatrix& Model::Impl::assemble(double t, const double* y, RhsPart part) {
    const std::int64_t size = layout.size();
    if (cache_valid && cached_part == part && cached_time == t && neighbors.build_count() == pattern_built_at &&
        std::memcmp(cached_state.data(), y, sizeof(double) * size) == 0) {
        return cached_jacobian;
    }
    const bool explicit_terms = part != RhsPart::Implicit;
    const bool implicit_terms = part != RhsPart::Explicit;
    evaluate(y, true);
    if (pattern_built_at != neighbors.build_count()) rebuild_pattern();
    CsrMatrix& jac = cached_jacobian;
    if (jac.row_start != pattern.row_start || jac.col_index != pattern.col_index) jac = pattern;
    std::fill(jac.values.begin(), jac.values.end(), 0.0);

    const int n = layout.particles;
    if (options.implicit_kinematics ? implicit_terms : explicit_terms) {
        for (std::int64_t r = 0; r < layout.block_size(Block::Position); ++r) jac.values[jac.row_start[r]] = 1.0;
    }
    const ConstMatrixMap x = layout.positions(y);
    const ConstMatrixMap v = layout.velocities(y);
    const ConstVectorMap T = layout.temperatures(y);
    ScatterSink sink(layout, jac);
    sink.force_scale = Vector::Zero(n);
    sink.heat_scale = Vector::Zero(n);
    sink.gradient_scale = Vector::Zero(n);
    for (int i = 0; i < n; ++i) {
        const double c = terms.capacity[i];
        if (!held_velocity[i]) sink.force_scale[i] = 1.0 / system.masses()[i];
        if (!held_temperature[i]) {
            sink.heat_scale[i] = 1.0 / c;
            if (options.heat.closure == HeatClosure::Consistent) sink.gradient_scale[i] = -terms.heat_power[i] / (c * c);
        }
    }

    // Conservative part: forces are explicit, dE/dT (through the closure) implicit.
    const Vector force_scale = sink.force_scale;
    if (!explicit_terms) sink.force_scale.setZero();
    if (!implicit_terms) sink.gradient_scale.setZero();
    if (explicit_terms || options.heat.closure == HeatClosure::Consistent) {
        potential.add_jacobian(system.box(), neighbors, x, T, sink);
    }
    sink.force_scale = force_scale;
    sink.gradient_scale.setZero();

    if (implicit_terms && dissipation_on) {
        add_dissipation_jacobian(options.dissipation, options.heat.heating, terms.stencil, v, terms.weights, sink);
        if (options.dissipation.weight == DissipationWeight::PotentialShare) {
            const ParticleEnergyJacobian de = particle_energy_jacobian(potential, system.box(), neighbors, x, T, terms.potential);
            for (int i = 0; i < n; ++i) {
                const double e = terms.potential.particle_energy[i];
                const double sign = e > 0.0 ? 1.0 : (e < 0.0 ? -1.0 : 0.0);
                if (sign == 0.0) continue;
                for (std::int64_t k = de.offsets[i]; k < de.offsets[i + 1]; ++k) {
                    const int m = de.particle[k];
                    Vec3 dwx = Vec3::Zero();
                    dwx.head(layout.dim) = sign * de.d_position.col(k);
                    const double dwT = sign * de.d_temperature[k];
                    add_weight_chain_rule(options.heat.heating, terms.stencil, terms.dissipation, v, i, Block::Position, m,
                                          dwx.data(), sink);
                    add_weight_chain_rule(options.heat.heating, terms.stencil, terms.dissipation, v, i,
                                          Block::Temperature, m, &dwT, sink);
                }
            }
        }
    }
    if (implicit_terms && conduction_on) {
        add_conduction_jacobian(options.heat, options.potential.r0, system.box(), x, T, neighbors, sink);
    }

    cached_state.assign(y, y + size);
    cached_time = t;
    cached_part = part;
    cache_valid = true;
    return jac;
}

void Model::jacobian(double t, const double* y, RhsPart part, CsrMatrix& jac) {
    const CsrMatrix& assembled = impl_->assemble(t, y, part);
    if (jac.row_start != assembled.row_start || jac.col_index != assembled.col_index) {
        jac = assembled;
    } else {
        jac.values = assembled.values;
    }
}

void Model::jacobian_times_vector(double t, const double* y, const double* v, double* jv, RhsPart part) {
    impl_->assemble(t, y, part).multiply(v, jv);
}

}  // namespace mesotherm
