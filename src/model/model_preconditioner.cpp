// Block preconditioner of the model: velocity-velocity and temperature-temperature blocks,
// assembled on their own (the terms skip every position coupling for it).
//
// P = [[I, -gamma I, 0], [0, I - gamma J_vv, 0], [0, 0, I - gamma J_TT]] is block upper
// triangular, so P z = r is solved by two block solves (sparse LU or AMG V-cycles,
// ModelOptions::block_solver) and one update of the x block. The velocity block is exact (two
// hops) or compact (the viscous operator of each particle's nearest stencil members, one hop;
// ModelOptions::velocity_block); the temperature block is exact either way (the built-in terms
// couple temperatures within one list hop, so the compact mode stores only that).

#include "mesotherm/error.hpp"
#include "linear/block_solver.hpp"
#include "model/model_impl.hpp"

namespace mesotherm {
namespace {

/// The pattern of a block whose row r of particle i = r / width couples to every member j of
/// hood(i), @p width columns each (velocity block: width D, temperature block: 1).
void build_block_pattern(const Neighbourhoods& hoods, int particles, int width, CsrMatrix& block) {
    block.rows = block.cols = std::int64_t(particles) * width;
    block.row_start.assign(1, 0);
    block.row_start.reserve(std::size_t(block.rows) + 1);
    // Exact sizes: growth by doubling would leave up to half the largest array unused.
    block.col_index.clear();
    block.col_index.shrink_to_fit();
    block.col_index.reserve(std::size_t(hoods.members.size()) * width * width);
    for (int i = 0; i < particles; ++i)
        for (int r = 0; r < width; ++r) {
            for (std::int64_t m = hoods.start[i]; m < hoods.start[i + 1]; ++m)
                for (int c = 0; c < width; ++c) block.col_index.push_back(std::int64_t(hoods.members[m]) * width + c);
            block.row_start.push_back(block.nonzeros());
        }
    block.values.assign(block.col_index.size(), 0.0);
}

/// Adds -gamma times the velocity-velocity blocks (force rows, scaled by 1/m_i) and the
/// temperature-temperature blocks (heat rows by 1/c_i, dE/dT rows by -P_i/c_i^2) of d f / dy
/// into their patterns, and tells the terms that nothing else is wanted, so they skip the
/// position couplings. Every block goes to row i alone, so terms may add rows concurrently.
class StiffBlockSink final : public JacobianSink {
public:
    /// Row scales of d y'/d y: 1/m_i, 1/c_i and -P_i/c_i^2 (0 for held rows).
    struct RowScales {
        const Matrix& force;  // D x N
        const Vector& heat;
        const Vector& gradient;
    };
    /// The blocks, their neighbourhoods and, for a compact velocity block, its stencil members
    /// (null: exact blocks, and a coupling outside the pattern is a bug).
    struct Blocks {
        CsrMatrix& velocity;
        const Neighbourhoods& velocity_hoods;
        CsrMatrix& temperature;
        const Neighbourhoods& temperature_hoods;
        const std::vector<char>* compact_members;
    };

    /// @p velocity_width: D for a block of D x D couplings, 1 for a scalar block (each coupling
    /// reduced to its mean diagonal).
    StiffBlockSink(int dim, int velocity_width, double gamma, RowScales scales, Blocks blocks)
        : dim_(dim), width_(velocity_width), gamma_(gamma), scales_(scales), blocks_(blocks) {}

    DerivativeChannels on;

    bool wants(Output out, Block var) const override {
        switch (out) {
        case Output::Force: return on.force && var == Block::Velocity;
        case Output::Heat: return on.heat && var == Block::Temperature;
        case Output::TemperatureGradient: return on.gradient && var == Block::Temperature;
        case Output::PositionRate: return false;
        }
        return false;
    }
    bool concurrent_rows() const override { return true; }
    const std::vector<char>* compact_members() const override { return blocks_.compact_members; }

    void add(Output out, Block var, int i, int j, const double* block) override {
        if (!wants(out, var)) return;
        const bool velocity = out == Output::Force;
        const std::int64_t slot = (velocity ? blocks_.velocity_hoods : blocks_.temperature_hoods).position(i, j);
        if (slot < 0) {
            // A compact block is an approximation: couplings beyond it (a host term's) are left out.
            require_invariant(blocks_.compact_members != nullptr,
                              "preconditioner: a coupling lies outside the two-hop neighbourhood");
            return;
        }
        if (velocity) {
            // Row scales per component (0 on a held one).
            CsrMatrix& v = blocks_.velocity;
            if (width_ == 1) {
                double trace = 0.0;
                for (int r = 0; r < dim_; ++r) trace += scales_.force(r, i) * block[r * dim_ + r];
                v.values[v.row_start[i] + slot] += -gamma_ * trace / dim_;
                return;
            }
            for (int r = 0; r < dim_; ++r) {
                const double scale = -gamma_ * scales_.force(r, i);
                double* row = v.values.data() + v.row_start[std::int64_t(i) * dim_ + r] + slot * dim_;
                for (int c = 0; c < dim_; ++c) row[c] += scale * block[c * dim_ + r];
            }
            return;
        }
        const double scale = -gamma_ * (out == Output::Heat ? scales_.heat[i] : scales_.gradient[i]);
        CsrMatrix& T = blocks_.temperature;
        T.values[T.row_start[i] + slot] += scale * block[0];
    }

private:
    int dim_;
    int width_;
    double gamma_;
    RowScales scales_;
    Blocks blocks_;
};

/// Adds @p amount times the identity to @p block (every row holds its diagonal: i is in hood(i)).
void add_to_diagonal(const Neighbourhoods& hoods, int width, double amount, CsrMatrix& block) {
    for (std::int64_t row = 0; row < block.rows; ++row) {
        const int i = static_cast<int>(row / width);
        block.values[block.row_start[row] + hoods.position(i, i) * width + row % width] += amount;
    }
}

/// I - gamma J becomes I - (ratio gamma) J: every entry times ratio, plus 1 - ratio on the
/// diagonal. The J part then carries an absolute error of about 1e-16, nothing beside 1.
void rescale_block(const Neighbourhoods& hoods, int width, double ratio, CsrMatrix& block) {
    for (double& value : block.values) value *= ratio;
    add_to_diagonal(hoods, width, 1.0 - ratio, block);
}

void factor(BlockSolverBackend& solver, const CsrMatrix& block, int unknowns_per_node, const char* name) {
    try {
        solver.factor(block, unknowns_per_node);
    } catch (const Error& error) {
        throw Error(std::string("preconditioner: the ") + name + " block could not be factorised (" + error.what() +
                    ")");
    }
}

}  // namespace

void Model::preconditioner_setup(double t, const double* y, double gamma, RhsPart part) {
    Impl& m = *impl_;
    m.assemble_blocks(t, y, gamma, part);
    m.throw_if_stop_requested();  // each factorisation is one uninterruptible library call
    if (!m.velocity_solver) {
        const BlockSolver kind = resolve_block_solver(m.options.block_solver, m.layout.particles, m.layout.dim);
        m.velocity_solver = make_block_solver(kind, m.options.amg_cycles);
        m.temperature_solver = make_block_solver(kind, m.options.amg_cycles);
    }
    m.factor_blocks(gamma, part);
}

Model::PreconditionerBlocks Model::assemble_preconditioner_blocks(double t, const double* y, double gamma,
                                                                  RhsPart part) {
    Impl& m = *impl_;
    m.assemble_blocks(t, y, gamma, part);
    return {m.velocity_block, m.velocity_block_width(), m.temperature_block, m.position_coupling(gamma, part)};
}

void Model::release_preconditioner_blocks() {
    Impl& m = *impl_;
    m.velocity_block = CsrMatrix{};
    m.temperature_block = CsrMatrix{};
    m.velocity_hoods = Neighbourhoods{};
    m.temperature_hoods = Neighbourhoods{};
    m.blocks_built_at = -1;  // the next set-up builds the patterns again
    m.blocks_gamma = 0.0;
}

double Model::Impl::position_coupling(double gamma, RhsPart part) const {
    // Without x' = v in the part the x block of P is the identity.
    const bool kinematics = part == RhsPart::Full || (part == RhsPart::Implicit) == options.implicit_kinematics;
    return kinematics ? gamma : 0.0;
}

int Model::Impl::velocity_block_width() const {
    return options.velocity_block == VelocityBlock::Scalar ? 1 : layout.dim;
}

bool Model::Impl::rebuild_block_patterns() {
    const int n = layout.particles;
    Neighbourhoods velocity, temperature;
    if (options.velocity_block != VelocityBlock::Exact) {
        // Members are chosen at the list's build positions and fixed for its lifetime, so the
        // patterns are too, whatever states were evaluated since.
        PairGeometryBuffer at_build;
        at_build.build(system.box(), neighbors, neighbors.reference_positions(), range);
        const PairGeometry& pairs = at_build.view();
        const double radius = options.compact_block_radius * options.potential.r0;
        compact_members.assign(std::size_t(pairs.entries()), 0);
        for (std::int64_t e = 0; e < pairs.entries(); ++e) compact_members[std::size_t(e)] = pairs.distance[e] < radius;
        velocity.build_stencil_sharing(pairs, compact_members);
        temperature.build_one_hop(pairs, range);
    } else {
        velocity.build_two_hop(neighbors, n);
        temperature = velocity;
    }
    blocks_built_at = neighbors.build_count();
    const bool same = velocity == velocity_hoods && temperature == temperature_hoods && velocity_block.rows > 0;
    if (same) return true;
    velocity_hoods = std::move(velocity);
    temperature_hoods = std::move(temperature);
    build_block_pattern(velocity_hoods, n, velocity_block_width(), velocity_block);
    build_block_pattern(temperature_hoods, n, 1, temperature_block);
    return false;
}

void Model::Impl::assemble_blocks(double t, const double* y, double gamma, RhsPart part) {
    Impl& m = *this;
    m.blocks_gamma = 0.0;  // until the new blocks are factorised
    m.evaluate(t, y, part, true);
    m.update_row_scales();
    if (m.blocks_built_at != m.neighbors.build_count()) m.rebuild_block_patterns();
    std::fill(m.velocity_block.values.begin(), m.velocity_block.values.end(), 0.0);
    std::fill(m.temperature_block.values.begin(), m.temperature_block.values.end(), 0.0);
    const bool exact = m.options.velocity_block == VelocityBlock::Exact;
    const int width = m.velocity_block_width();
    StiffBlockSink sink(m.layout.dim, width, gamma, {m.force_scale, m.heat_scale, m.gradient_scale},
                        {m.velocity_block, m.velocity_hoods, m.temperature_block, m.temperature_hoods,
                         exact ? nullptr : &m.compact_members});
    m.add_term_jacobians(t, y, part, sink.on, sink);
    add_to_diagonal(m.velocity_hoods, width, 1.0, m.velocity_block);
    add_to_diagonal(m.temperature_hoods, 1, 1.0, m.temperature_block);
}

bool Model::preconditioner_rescale(double gamma, RhsPart part) {
    Impl& m = *impl_;
    if (m.blocks_gamma <= 0.0 || m.blocks_part != static_cast<int>(part) || !(gamma > 0.0)) return false;
    if (m.blocks_built_at != m.neighbors.build_count()) {
        // A rebuilt list leaves the blocks' Jacobian data as good as it was, and their values usable
        // when their patterns came out the same (a solid, or members that stayed members).
        if (!m.rebuild_block_patterns()) {
            m.blocks_gamma = 0.0;
            return false;
        }
    }
    const double ratio = gamma / m.blocks_gamma;
    m.blocks_gamma = 0.0;  // until the factorisations below succeed
    rescale_block(m.velocity_hoods, m.velocity_block_width(), ratio, m.velocity_block);
    rescale_block(m.temperature_hoods, 1, ratio, m.temperature_block);
    m.throw_if_stop_requested();
    m.factor_blocks(gamma, part);
    return true;
}

void Model::Impl::factor_blocks(double gamma, RhsPart part) {
    factor(*velocity_solver, velocity_block, velocity_block_width(), "velocity");
    throw_if_stop_requested();
    factor(*temperature_solver, temperature_block, 1, "temperature");
    preconditioner_gamma = position_coupling(gamma, part);
    blocks_gamma = gamma;
    blocks_part = static_cast<int>(part);
}

void Model::preconditioner_solve(const double* r, double* z) {
    Impl& m = *impl_;
    const StateLayout& L = m.layout;
    const std::int64_t nv = L.block_size(Block::Velocity);
    if (m.velocity_block_width() == 1)
        solve_by_component(*m.velocity_solver, L.dim, L.particles, r + L.offset(Block::Velocity),
                           z + L.offset(Block::Velocity), m.component_scratch);
    else
        m.velocity_solver->solve(r + L.offset(Block::Velocity), z + L.offset(Block::Velocity));
    m.temperature_solver->solve(r + L.offset(Block::Temperature), z + L.offset(Block::Temperature));
    Eigen::Map<Eigen::VectorXd> zx(z + L.offset(Block::Position), nv);
    const Eigen::Map<const Eigen::VectorXd> zv(z + L.offset(Block::Velocity), nv);
    zx = Eigen::Map<const Eigen::VectorXd>(r + L.offset(Block::Position), nv) + m.preconditioner_gamma * zv;
}

}  // namespace mesotherm
