#pragma once
/// @file oscillator_chain.hpp
/// @brief A damped harmonic chain in the [x, v, T] layout whose dashpots heat the particles:
///        linear mechanics with a closed-form solution, exact Jacobian, an explicit/implicit
///        split and an exactly conserved energy. Used to test every integrator back end.
///
/// N particles of mass m in D dimensions, displacements x_i from equilibrium. Bonds join
/// neighbours and the two end particles to fixed walls; each bond is a spring k and a
/// dashpot c acting on every component. A particle-particle bond with relative velocity w
/// dissipates c |w|^2, half to each particle's heat c_T T; a wall bond gives all of it to its
/// particle. Neighbouring temperatures conduct with conductance kappa.
///   H = sum m|v|^2/2 + sum_bonds k|dx|^2/2 + sum c_T T   is exactly conserved.
/// Split: Explicit = x' = v and the spring force; Implicit = damping, heating, conduction.

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "mesotherm/error.hpp"
#include "mesotherm/ode_problem.hpp"

namespace mesotherm::testing {

/// Physical and numerical parameters of the chain.
struct ChainParameters {
    int particles = 4;
    int dim = 2;
    double mass = 1.0;
    double spring = 1.0;          ///< k
    double damping = 0.0;         ///< c
    double heat_capacity = 1.0;   ///< c_T
    double conductance = 0.0;     ///< kappa
    /// When > 0, pattern_version() increments every this many accepted steps and the
    /// pattern alternates between nearest and next-nearest velocity couplings (the extra
    /// entries are explicit zeros), to exercise KLU re-analysis.
    int pattern_change_every = 0;
};

/// The chain as an OdeProblem (see the file comment).
class OscillatorChain : public OdeProblem {
public:
    explicit OscillatorChain(ChainParameters p) : p_(p), layout_{p.dim, p.particles} {
        for (int i = -1; i < p.particles; ++i) {
            const int j = i + 1 < p.particles ? i + 1 : -1;
            bonds_.push_back({i, j});  // (-1, 0), (0, 1), ..., (N-1, -1)
        }
    }

    const ChainParameters& parameters() const { return p_; }
    StateLayout layout() const override { return layout_; }

    void rhs(double, const double* y, double* ydot, RhsPart part) override {
        const auto n = layout_.size();
        for (std::int64_t i = 0; i < n; ++i) ydot[i] = 0.0;
        const auto v0 = layout_.offset(Block::Velocity);
        const auto T0 = layout_.offset(Block::Temperature);
        const bool expl = part != RhsPart::Implicit, impl = part != RhsPart::Explicit;
        if (expl)
            for (std::int64_t i = 0; i < v0; ++i) ydot[i] = y[v0 + i];
        for (const auto& [a, b] : bonds_) {
            double w2 = 0.0;
            for (int d = 0; d < p_.dim; ++d) {
                const double dx = component(y, Block::Position, b, d) - component(y, Block::Position, a, d);
                const double w = component(y, Block::Velocity, b, d) - component(y, Block::Velocity, a, d);
                w2 += w * w;
                const double force = (expl ? p_.spring * dx : 0.0) + (impl ? p_.damping * w : 0.0);
                if (a >= 0) ydot[layout_.index(Block::Velocity, a, d)] += force / p_.mass;
                if (b >= 0) ydot[layout_.index(Block::Velocity, b, d)] -= force / p_.mass;
            }
            if (!impl) continue;
            const double heat = p_.damping * w2 / p_.heat_capacity;
            const double share = (a >= 0 && b >= 0) ? 0.5 : 1.0;
            if (a >= 0) ydot[T0 + a] += share * heat;
            if (b >= 0) ydot[T0 + b] += share * heat;
            if (a >= 0 && b >= 0) {
                const double flow = p_.conductance * (y[T0 + b] - y[T0 + a]) / p_.heat_capacity;
                ydot[T0 + a] += flow;
                ydot[T0 + b] -= flow;
            }
        }
    }

    /// The exact Jacobian of @p part as a dense matrix (n is small).
    Eigen::MatrixXd dense_jacobian(const double* y, RhsPart part) const {
        const auto n = layout_.size();
        Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
        const auto v0 = layout_.offset(Block::Velocity);
        const auto T0 = layout_.offset(Block::Temperature);
        const bool expl = part != RhsPart::Implicit, impl = part != RhsPart::Explicit;
        if (expl)
            for (std::int64_t i = 0; i < v0; ++i) J(i, v0 + i) = 1.0;
        for (const auto& [a, b] : bonds_) {
            const double share = (a >= 0 && b >= 0) ? 0.5 : 1.0;
            for (int d = 0; d < p_.dim; ++d) {
                // force on a = k (x_b - x_a) + c (v_b - v_a); on b the opposite.
                for (const auto& [block, coefficient] :
                     {std::pair{Block::Position, expl ? p_.spring : 0.0}, std::pair{Block::Velocity, impl ? p_.damping : 0.0}}) {
                    if (coefficient == 0.0) continue;
                    const double g = coefficient / p_.mass;
                    if (a >= 0) J(layout_.index(Block::Velocity, a, d), layout_.index(block, a, d)) -= g;
                    if (a >= 0 && b >= 0) J(layout_.index(Block::Velocity, a, d), layout_.index(block, b, d)) += g;
                    if (b >= 0) J(layout_.index(Block::Velocity, b, d), layout_.index(block, b, d)) -= g;
                    if (a >= 0 && b >= 0) J(layout_.index(Block::Velocity, b, d), layout_.index(block, a, d)) += g;
                }
                if (!impl) continue;
                const double w = component(y, Block::Velocity, b, d) - component(y, Block::Velocity, a, d);
                const double dheat_dvb = share * 2.0 * p_.damping * w / p_.heat_capacity;
                for (int receiver : {a, b}) {
                    if (receiver < 0) continue;
                    if (b >= 0) J(T0 + receiver, layout_.index(Block::Velocity, b, d)) += dheat_dvb;
                    if (a >= 0) J(T0 + receiver, layout_.index(Block::Velocity, a, d)) -= dheat_dvb;
                }
            }
            if (impl && a >= 0 && b >= 0) {
                const double g = p_.conductance / p_.heat_capacity;
                J(T0 + a, T0 + a) -= g;
                J(T0 + a, T0 + b) += g;
                J(T0 + b, T0 + b) -= g;
                J(T0 + b, T0 + a) += g;
            }
        }
        return J;
    }

    void jacobian(double, const double* y, RhsPart part, CsrMatrix& jac) override {
        if (jac.rows != layout_.size() || built_version_ != version_) build_pattern(jac);
        const Eigen::MatrixXd J = dense_jacobian(y, part);
        for (std::int64_t r = 0; r < jac.rows; ++r)
            for (std::int64_t k = jac.row_start[r]; k < jac.row_start[r + 1]; ++k) jac.values[k] = J(r, jac.col_index[k]);
        ++jacobian_calls_;
    }

    void jacobian_times_vector(double, const double* y, const double* v, double* jv, RhsPart part) override {
        const auto n = layout_.size();
        Eigen::Map<Eigen::VectorXd>(jv, n) = dense_jacobian(y, part) * Eigen::Map<const Eigen::VectorXd>(v, n);
    }

    std::int64_t pattern_version() const override { return version_; }

    void preconditioner_setup(double, const double* y, double gamma, RhsPart part) override {
        // Exact v-v and T-T blocks of I - gamma J, identity on x.
        const Eigen::MatrixXd J = dense_jacobian(y, part);
        const auto v0 = layout_.offset(Block::Velocity), nv = layout_.block_size(Block::Velocity);
        const auto T0 = layout_.offset(Block::Temperature), nT = layout_.block_size(Block::Temperature);
        vv_.compute(Eigen::MatrixXd::Identity(nv, nv) - gamma * J.block(v0, v0, nv, nv));
        tt_.compute(Eigen::MatrixXd::Identity(nT, nT) - gamma * J.block(T0, T0, nT, nT));
        ++preconditioner_setups_;
    }

    void preconditioner_solve(const double* r, double* z) override {
        const auto v0 = layout_.offset(Block::Velocity), nv = layout_.block_size(Block::Velocity);
        const auto T0 = layout_.offset(Block::Temperature), nT = layout_.block_size(Block::Temperature);
        for (std::int64_t i = 0; i < v0; ++i) z[i] = r[i];
        Eigen::Map<Eigen::VectorXd>(z + v0, nv) = vv_.solve(Eigen::Map<const Eigen::VectorXd>(r + v0, nv));
        Eigen::Map<Eigen::VectorXd>(z + T0, nT) = tt_.solve(Eigen::Map<const Eigen::VectorXd>(r + T0, nT));
    }

    void step_accepted(double, const double*) override {
        ++accepted_steps_;
        if (p_.pattern_change_every > 0 && accepted_steps_ % p_.pattern_change_every == 0) {
            ++version_;
            ++rebuilds_;
        }
    }

    double energy(double, const double* y) override { return mechanical_energy(y) + heat(y); }

    std::int64_t neighbor_rebuilds() const override { return rebuilds_; }

    /// Kinetic plus spring energy.
    double mechanical_energy(const double* y) const {
        double e = 0.0;
        const auto v0 = layout_.offset(Block::Velocity);
        for (std::int64_t i = 0; i < v0; ++i) e += 0.5 * p_.mass * y[v0 + i] * y[v0 + i];
        for (const auto& [a, b] : bonds_)
            for (int d = 0; d < p_.dim; ++d) {
                const double dx = component(y, Block::Position, b, d) - component(y, Block::Position, a, d);
                e += 0.5 * p_.spring * dx * dx;
            }
        return e;
    }
    /// Thermal energy sum c_T T.
    double heat(const double* y) const {
        double q = 0.0;
        for (int i = 0; i < p_.particles; ++i) q += p_.heat_capacity * y[layout_.index(Block::Temperature, i)];
        return q;
    }

    /// A = [[0, I], [-K/m, -C/m]] of the mechanical part (x, v) = first 2 N D entries.
    Eigen::MatrixXd mechanical_matrix() const {
        std::vector<double> y(layout_.size(), 0.0);
        const Eigen::MatrixXd J = dense_jacobian(y.data(), RhsPart::Full);
        const auto m = 2 * layout_.block_size(Block::Position);
        return J.topLeftCorner(m, m);  // heating derivatives vanish at v = 0
    }

    /// Exact x and v at time t from (x, v) at 0 (matrix exponential), with T chosen so that
    /// the total heat is exact (individual temperatures are not closed-form).
    std::vector<double> exact_mechanics(double t, const std::vector<double>& y0) const {
        const auto m = 2 * layout_.block_size(Block::Position);
        const Eigen::MatrixXd A = mechanical_matrix();
        const Eigen::VectorXd z = (A * t).exp() * Eigen::Map<const Eigen::VectorXd>(y0.data(), m);
        std::vector<double> y(y0);
        for (std::int64_t i = 0; i < m; ++i) y[i] = z[i];
        return y;
    }

    /// Largest |eigenvalue| of the damping block -C/m (the explicit stiffness).
    double damping_rate() const {
        const auto nv = layout_.block_size(Block::Velocity), v0 = layout_.offset(Block::Velocity);
        std::vector<double> y(layout_.size(), 0.0);
        const Eigen::MatrixXd Cv = dense_jacobian(y.data(), RhsPart::Implicit).block(v0, v0, nv, nv);
        return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Cv).eigenvalues().cwiseAbs().maxCoeff();
    }

    /// Number of step_accepted() calls so far.
    std::int64_t accepted_steps() const { return accepted_steps_; }
    /// Number of matrix Jacobian evaluations requested so far.
    std::int64_t jacobian_calls() const { return jacobian_calls_; }
    /// Number of preconditioner setups requested so far.
    std::int64_t preconditioner_setups() const { return preconditioner_setups_; }

    /// A smooth non-trivial initial state: displacements and velocities per particle and
    /// component, temperatures 1.
    std::vector<double> initial_state() const {
        std::vector<double> y(layout_.size(), 0.0);
        for (int i = 0; i < p_.particles; ++i) {
            for (int d = 0; d < p_.dim; ++d) {
                y[layout_.index(Block::Position, i, d)] = 0.3 * std::sin(1.0 + i + 2.0 * d);
                y[layout_.index(Block::Velocity, i, d)] = 0.2 * std::cos(0.5 + 2.0 * i - d);
            }
            y[layout_.index(Block::Temperature, i)] = 1.0 + 0.1 * i;
        }
        return y;
    }

private:
    double component(const double* y, Block block, int particle, int d) const {
        return particle < 0 ? 0.0 : y[layout_.index(block, particle, d)];  // walls sit still at 0
    }

    void build_pattern(CsrMatrix& jac) const {
        const auto n = layout_.size();
        // Irregular nonzero velocities, so that no heating derivative cancels by accident.
        std::vector<double> probe(n, 1.0);
        for (int i = 0; i < p_.particles; ++i)
            for (int d = 0; d < p_.dim; ++d)
                probe[layout_.index(Block::Velocity, i, d)] = 2.0 + std::sin(1.7 * i * i + 0.9 * d + 0.3);
        ChainParameters all = p_;
        OscillatorChain full_coupling(all);
        full_coupling.p_.damping = all.damping != 0.0 ? all.damping : 1.0;
        full_coupling.p_.conductance = all.conductance != 0.0 ? all.conductance : 1.0;
        const Eigen::MatrixXd J = full_coupling.dense_jacobian(probe.data(), RhsPart::Full);
        const bool wide = version_ % 2 == 1;  // alternate pattern: next-nearest v couplings too
        jac.rows = jac.cols = n;
        jac.row_start.assign(1, 0);
        jac.col_index.clear();
        for (std::int64_t r = 0; r < n; ++r) {
            for (std::int64_t c = 0; c < n; ++c) {
                bool present = J(r, c) != 0.0;
                if (wide && r >= layout_.offset(Block::Velocity) && r < layout_.offset(Block::Temperature) &&
                    c >= layout_.offset(Block::Velocity) && c < layout_.offset(Block::Temperature) &&
                    std::abs((r - c) / p_.dim) <= 2 && (r - c) % p_.dim == 0)
                    present = true;
                if (present) jac.col_index.push_back(c);
            }
            jac.row_start.push_back(static_cast<std::int64_t>(jac.col_index.size()));
        }
        jac.values.assign(jac.col_index.size(), 0.0);
        built_version_ = version_;
    }

    ChainParameters p_;
    StateLayout layout_;
    std::vector<std::pair<int, int>> bonds_;
    std::int64_t version_ = 0;
    mutable std::int64_t built_version_ = -1;
    std::int64_t accepted_steps_ = 0;
    std::int64_t rebuilds_ = 0;
    std::int64_t jacobian_calls_ = 0;
    std::int64_t preconditioner_setups_ = 0;
    Eigen::PartialPivLU<Eigen::MatrixXd> vv_, tt_;
};

}  // namespace mesotherm::testing
