// Block preconditioner of the model: exact velocity-velocity and temperature-temperature blocks.
//
// P = [[I, -gamma I, 0], [0, I - gamma J_vv, 0], [0, 0, I - gamma J_TT]] is block upper
// triangular, so P z = r is solved by two sparse LU solves and one update of the x block.

#include "mesotherm/error.hpp"
#include "model/model_impl.hpp"

namespace mesotherm {
namespace {

/// I - gamma * (the square block starting at @p offset with @p size rows of the Jacobian with
/// pattern @p jac and @p values).
SparseColumnMatrix shifted_block(const CsrMatrix& jac, const std::vector<double>& values, std::int64_t offset,
                                 std::int64_t size, double gamma) {
    std::vector<Eigen::Triplet<double, std::int64_t>> entries;
    for (std::int64_t r = 0; r < size; ++r) {
        entries.emplace_back(r, r, 1.0);
        for (std::int64_t k = jac.row_start[offset + r]; k < jac.row_start[offset + r + 1]; ++k) {
            const std::int64_t c = jac.col_index[k] - offset;
            if (c >= 0 && c < size && values[k] != 0.0) entries.emplace_back(r, c, -gamma * values[k]);
        }
    }
    SparseColumnMatrix m(size, size);
    m.setFromTriplets(entries.begin(), entries.end());
    return m;
}

void factor(Eigen::SparseLU<SparseColumnMatrix>& solver, const SparseColumnMatrix& m, const char* block) {
    solver.analyzePattern(m);
    solver.factorize(m);
    require(solver.info() == Eigen::Success,
            std::string("preconditioner: the ") + block + " block could not be factorised");
}

}  // namespace

void Model::preconditioner_setup(double t, const double* y, double gamma, RhsPart part) {
    Impl& m = *impl_;
    const std::vector<double>& values = m.assemble(t, y, part);
    const CsrMatrix& jac = m.pattern;
    const StateLayout& L = m.layout;
    factor(m.velocity_solver,
           shifted_block(jac, values, L.offset(Block::Velocity), L.block_size(Block::Velocity), gamma), "velocity");
    factor(m.temperature_solver,
           shifted_block(jac, values, L.offset(Block::Temperature), L.block_size(Block::Temperature), gamma),
           "temperature");
    // Without x' = v in the part the x block of P is the identity.
    const bool kinematics = part == RhsPart::Full ||
                            (part == RhsPart::Implicit) == m.options.implicit_kinematics;
    m.preconditioner_gamma = kinematics ? gamma : 0.0;
}

void Model::preconditioner_solve(const double* r, double* z) {
    Impl& m = *impl_;
    const StateLayout& L = m.layout;
    const std::int64_t nv = L.block_size(Block::Velocity), nt = L.block_size(Block::Temperature);
    const Eigen::Map<const Eigen::VectorXd> rv(r + L.offset(Block::Velocity), nv);
    const Eigen::Map<const Eigen::VectorXd> rt(r + L.offset(Block::Temperature), nt);
    Eigen::Map<Eigen::VectorXd> zx(z + L.offset(Block::Position), nv);
    Eigen::Map<Eigen::VectorXd> zv(z + L.offset(Block::Velocity), nv);
    Eigen::Map<Eigen::VectorXd> zt(z + L.offset(Block::Temperature), nt);
    zv = m.velocity_solver.solve(rv);
    zt = m.temperature_solver.solve(rt);
    zx = Eigen::Map<const Eigen::VectorXd>(r + L.offset(Block::Position), nv) + m.preconditioner_gamma * zv;
}

}  // namespace mesotherm
