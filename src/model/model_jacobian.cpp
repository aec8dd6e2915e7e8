// The model's Jacobian: a fixed two-hop pattern and a sink that scatters physics blocks into it.

#include <algorithm>
#include <cmath>
#include <cstring>

#include "mesotherm/error.hpp"
#include "mesotherm/physics/particle_energy_jacobian.hpp"
#include "model/model_impl.hpp"

namespace mesotherm {

namespace {

/// Scales physics blocks into rows of d y'/d y: Force rows by 1/m_i into v_i, Heat rows by
/// 1/c_i into T_i, TemperatureGradient rows (consistent closure) by -P_i/c_i^2 into T_i,
/// PositionRate rows unscaled into x_i. A zero scale drops the row (held particles), and a
/// channel switched off drops the block (an output the requested part excludes).
class ScatterSink final : public JacobianSink {
public:
    ScatterSink(const StateLayout& layout, const Neighbourhoods& hoods, const CsrMatrix& pattern, double* values)
        : layout_(layout), hoods_(hoods), pattern_(pattern), values_(values) {}

    const Matrix* force_scale = nullptr;  // D x N
    const Vector* heat_scale = nullptr;
    const Vector* gradient_scale = nullptr;
    const RigidBodies* rigid = nullptr;
    DerivativeChannels on;

    void add(Output out, Block var, int i, int j, const double* block) override {
        double scale = 1.0;
        switch (out) {
        case Output::Force:
            if (!on.force) return;
            if (force_scale->col(i).isZero(0.0)) return;
            break;
        case Output::Heat:
            if (!on.heat) return;
            scale = (*heat_scale)[i];
            break;
        case Output::TemperatureGradient:
            if (!on.gradient) return;
            scale = (*gradient_scale)[i];
            break;
        case Output::PositionRate:
            if (!on.position) return;
            break;
        }
        if (scale == 0.0) return;
        if (out == Output::PositionRate) return add_position_rate(var, i, j, block);
        // A v or T row of particle i holds [x of hood(i)][v of hood(i)][T of hood(i)]: one search
        // for j per block gives the slot of every entry.
        const std::int64_t slot = hoods_.position(i, j);
        if (slot < 0) outside_pattern(out, var, i, j);
        const int dim = layout_.dim;
        const std::int64_t hood = hoods_.size(i);
        const int rows = out == Output::Force ? dim : 1;
        const int cols = var == Block::Temperature ? 1 : dim;
        const std::int64_t segment = var == Block::Position ? 0 : var == Block::Velocity ? hood * dim : 2 * hood * dim;
        const Block row_block = out == Output::Force ? Block::Velocity : Block::Temperature;
        for (int r = 0; r < rows; ++r) {
            // Force rows scale per component: a held component's row is dropped. On a rigid
            // body's axis the row is its leader's (every member's hood is the body's, so the
            // slot is the same): the sum of the members' force rows, copied to the others later.
            const double row_scale = out == Output::Force ? (*force_scale)(r, i) : scale;
            const int body = out == Output::Force && rigid != nullptr ? rigid->body_of(i, r) : -1;
            const int row_particle = body >= 0 ? rigid->bodies()[std::size_t(body)].leader : i;
            const std::int64_t row_start = pattern_.row_start[layout_.index(row_block, row_particle, r)];
            double* row = values_ + row_start + segment + slot * cols;
            for (int c = 0; c < cols; ++c) row[c] += row_scale * block[c * rows + r];
        }
    }

private:
    // An x row holds x_i (a structural zero: the diagonal) and v_i (x' = v).
    void add_position_rate(Block var, int i, int j, const double* block) {
        if (var != Block::Velocity || i != j) outside_pattern(Output::PositionRate, var, i, j);
        const int dim = layout_.dim;
        for (int r = 0; r < dim; ++r)
            for (int c = 0; c < dim; ++c)
                if (c != r && block[c * dim + r] != 0.0) outside_pattern(Output::PositionRate, var, i, j);
        for (int r = 0; r < dim; ++r)
            values_[pattern_.row_start[layout_.index(Block::Position, i, r)] + 1] += block[r * dim + r];
    }

    [[noreturn]] static void outside_pattern(Output out, Block var, int i, int j) {
        throw Error("model: a Jacobian block (output " + std::to_string(static_cast<int>(out)) + " of particle " +
                    std::to_string(i) + ", variable block " + std::to_string(static_cast<int>(var)) +
                    " of particle " + std::to_string(j) + ") lies outside the two-hop pattern");
    }

    const StateLayout& layout_;
    const Neighbourhoods& hoods_;
    const CsrMatrix& pattern_;
    double* values_;
};

}  // namespace

DerivativeChannels Model::Impl::derivative_channels(const Term& term, RhsPart part) const {
    const TermParts p = term.parts();
    const bool heat = heat_in_part[static_cast<int>(part)];
    DerivativeChannels on;
    on.force = belongs_to(p.force, part);
    on.heat = heat && belongs_to(p.heat, part);
    on.gradient = options.heat.closure == HeatClosure::Consistent && heat && p.temperature_gradient;
    on.position = belongs_to(p.position_rate, part);
    return on;
}

void Model::Impl::rebuild_pattern() {
    const int n = layout.particles, dim = layout.dim;
    current_hoods();
    pattern = CsrMatrix{};
    pattern.rows = pattern.cols = layout.size();
    pattern.row_start.assign(1, 0);
    pattern.row_start.reserve(layout.size() + 1);
    // x rows: dx_i/dt = v_i only, and the diagonal (a structural zero) so that the pattern is
    // the one sparse direct solvers factorise, I - gamma J.
    for (int i = 0; i < n; ++i)
        for (int a = 0; a < dim; ++a) {
            pattern.col_index.push_back(layout.index(Block::Position, i, a));
            pattern.col_index.push_back(layout.index(Block::Velocity, i, a));
            pattern.row_start.push_back(pattern.nonzeros());
        }
    // v and T rows: every variable of every particle within two hops, in column order.
    auto add_full_row = [&](int i) {
        for (Block b : {Block::Position, Block::Velocity, Block::Temperature})
            for (std::int64_t m = hoods.start[i]; m < hoods.start[i + 1]; ++m)
                for (int c = 0; c < (b == Block::Temperature ? 1 : dim); ++c)
                    pattern.col_index.push_back(layout.index(b, hoods.members[m], c));
        pattern.row_start.push_back(pattern.nonzeros());
    };
    for (int i = 0; i < n; ++i)
        for (int a = 0; a < dim; ++a) add_full_row(i);
    for (int i = 0; i < n; ++i) add_full_row(i);
    pattern.values.clear();
    pattern.values.shrink_to_fit();
    pattern_built_at = neighbors.build_count();
}

const Neighbourhoods& Model::Impl::current_hoods() {
    if (hoods_built_at != neighbors.build_count()) {
        hoods.build_two_hop(neighbors, layout.particles);
        rigid.merge_neighbourhoods(hoods);
        hoods_built_at = neighbors.build_count();
    }
    return hoods;
}

const CsrMatrix& Model::Impl::current_pattern() {
    if (pattern_built_at != neighbors.build_count()) rebuild_pattern();
    return pattern;
}

void Model::Impl::update_row_scales() {
    const int n = layout.particles;
    force_scale.resize(layout.dim, n);
    heat_scale.resize(n);
    gradient_scale.resize(n);
    for (int i = 0; i < n; ++i) {
        const double c = effective_capacity[i];
        for (int axis = 0; axis < layout.dim; ++axis) {
            const int body = rigid.body_of(i, axis);
            const double mass = body >= 0 ? rigid.bodies()[std::size_t(body)].mass : system.masses()[i];
            force_scale(axis, i) = held_component(i, axis) ? 0.0 : 1.0 / mass;
        }
        heat_scale[i] = held_temperature(i) ? 0.0 : 1.0 / c;
        gradient_scale[i] = held_temperature(i) ? 0.0 : -outputs.heat[i] / (c * c);
    }
}

void Model::Impl::assemble_into(double t, const double* y, RhsPart part, double* values) {
    evaluate(t, y, part, true);
    ++counters.jacobians;
    const CsrMatrix& pat = current_pattern();
    std::fill(values, values + pat.nonzeros(), 0.0);

    update_row_scales();
    ScatterSink sink(layout, hoods, pat, values);
    sink.force_scale = &force_scale;
    sink.heat_scale = &heat_scale;
    sink.gradient_scale = &gradient_scale;
    sink.rigid = &rigid;
    add_term_jacobians(t, y, part, sink.on, sink);
    copy_rigid_rows(pat, values);
}

void Model::Impl::copy_rigid_rows(const CsrMatrix& pat, double* values) const {
    for (const RigidBody& body : rigid.bodies())
        for (int axis = 0; axis < layout.dim; ++axis) {
            if (!body.axes[std::size_t(axis)]) continue;
            const std::int64_t from = pat.row_start[layout.index(Block::Velocity, body.leader, axis)];
            const std::int64_t length = pat.row_start[layout.index(Block::Velocity, body.leader, axis) + 1] - from;
            for (int i : body.members) {
                if (i == body.leader) continue;
                const std::int64_t to = pat.row_start[layout.index(Block::Velocity, i, axis)];
                std::copy(values + from, values + from + length, values + to);
            }
        }
}

void Model::Impl::add_term_jacobians(double t, const double* y, RhsPart part, DerivativeChannels& on,
                                     JacobianSink& sink) {
    const TermState state = state_at(t, y);
    const std::vector<char>& needed = evaluated_for[static_cast<int>(part)];
    for (std::size_t k = 0; k < terms.size(); ++k) {
        if (!needed[k]) continue;
        throw_if_stop_requested();
        on = derivative_channels(*terms[k], part);
        if (on.any()) terms[k]->add_jacobian(state, sink);
    }
}

const std::vector<double>& Model::Impl::assemble(double t, const double* y, RhsPart part) {
    const std::size_t size = static_cast<std::size_t>(layout.size());
    if (jacobian_part == static_cast<int>(part) && jacobian_time == t && jacobian_build == neighbors.build_count() &&
        std::memcmp(jacobian_state.data(), y, sizeof(double) * size) == 0) {
        return cached_values;
    }
    jacobian_part = -1;
    cached_values.resize(static_cast<std::size_t>(current_pattern().nonzeros()));
    assemble_into(t, y, part, cached_values.data());
    jacobian_state.assign(y, y + size);
    jacobian_time = t;
    jacobian_part = static_cast<int>(part);
    jacobian_build = neighbors.build_count();
    return cached_values;
}

void Model::jacobian(double t, const double* y, RhsPart part, CsrMatrix& jac) {
    const std::vector<double>& values = impl_->assemble(t, y, part);
    const CsrMatrix& pat = impl_->pattern;
    if (jac.row_start != pat.row_start || jac.col_index != pat.col_index) {
        jac.rows = pat.rows;
        jac.cols = pat.cols;
        jac.row_start = pat.row_start;
        jac.col_index = pat.col_index;
    }
    jac.values = values;
}

const CsrMatrix* Model::jacobian_pattern() { return &impl_->current_pattern(); }

void Model::jacobian_values(double t, const double* y, RhsPart part, double* values) {
    // Straight into the solver's matrix: no cached copy (a sparse solver asks once per setup).
    impl_->assemble_into(t, y, part, values);
}

void Model::jacobian_times_vector(double t, const double* y, const double* v, double* jv, RhsPart part) {
    Impl& m = *impl_;
    m.evaluate(t, y, part, true);
    ++m.counters.products;
    const StateLayout& L = m.layout;
    const TermDirection direction{L.positions(v), L.velocities(v), L.temperatures(v)};
    const TermState state = m.state_at(t, y);
    m.products.reset(L.dim, L.particles);
    m.discard.reset(L.dim, L.particles);
    const std::vector<char>& needed = m.evaluated_for[static_cast<int>(part)];
    const bool consistent = m.options.heat.closure == HeatClosure::Consistent;
    const bool heat = m.heat_in_part[static_cast<int>(part)];
    for (std::size_t k = 0; k < m.terms.size(); ++k) {
        if (!needed[k]) continue;
        if (!m.derivative_channels(*m.terms[k], part).any()) continue;
        TermOutputs d = m.outputs_for(*m.terms[k], part, m.products);
        m.terms[k]->apply_jacobian(state, direction, d);
    }
    MatrixMap jx = L.positions(jv);
    MatrixMap jvv = L.velocities(jv);
    VectorMap jT = L.temperatures(jv);
    jx = m.products.position_rate;
    const Vector& masses = m.system.masses();
    for (int i = 0; i < L.particles; ++i) {
        for (int axis = 0; axis < L.dim; ++axis)
            jvv(axis, i) = m.held_component(i, axis) ? 0.0 : m.products.force(axis, i) / masses[i];
        double dT = 0.0;
        if (heat && !m.held_temperature(i)) {
            const double c = m.effective_capacity[i];
            dT = m.products.heat[i] / c;
            if (consistent) dT -= m.outputs.heat[i] * m.products.gradient[i] / (c * c);
        }
        jT[i] = dT;
    }
    m.rigid.set_member_rates(m.products.force, jvv);
}

}  // namespace mesotherm
