#include "mesotherm/physics/dissipation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

template <int Dim> using Mat = Eigen::Matrix<double, Dim, Dim>;
template <int Dim> using Vec = Eigen::Matrix<double, Dim, 1>;

/// Particle i's stencil: itself (s = 0) then its neighbours, with the coefficients c_s of
/// L_i = sum_s v_k(s) c_s^T (c_0 = -G_i, c_s = g_ij).
template <int Dim>
struct LocalStencil {
    std::vector<int> particle;
    std::vector<Vec<Dim>> coeff;

    void gather(const GradientStencil& st, int i) {
        particle.assign(1, i);
        coeff.assign(1, -st.coefficient_sum.col(i));
        for (std::int64_t e = st.offsets[i]; e < st.offsets[i + 1]; ++e) {
            particle.push_back(st.neighbors[e]);
            coeff.push_back(st.coefficient.col(e));
        }
    }
    int size() const { return static_cast<int>(particle.size()); }

    Mat<Dim> gradient(const ConstMatrixRef& v) const {
        Mat<Dim> L = Mat<Dim>::Zero();
        for (int s = 0; s < size(); ++s) L.noalias() += Vec<Dim>(v.col(particle[s])) * coeff[s].transpose();
        return L;
    }
};

/// Q(S) and sigma = dQ/dS for strain rate S.
template <int Dim>
struct Rheology {
    double eta;
    double zeta;

    double form(const Mat<Dim>& S) const {
        const double tr = S.trace();
        const Mat<Dim> dev = S - (tr / Dim) * Mat<Dim>::Identity();
        return eta * dev.squaredNorm() + 0.5 * zeta * tr * tr;
    }
    /// sigma is linear in S, so it also maps a strain-rate change to a stress change.
    Mat<Dim> stress(const Mat<Dim>& S) const {
        const double tr = S.trace();
        return 2.0 * eta * (S - (tr / Dim) * Mat<Dim>::Identity()) + zeta * tr * Mat<Dim>::Identity();
    }
    /// Block (s, t) of C per unit weight: d^2 Q / dv_s dv_t.
    Mat<Dim> block(const Vec<Dim>& cs, const Vec<Dim>& ct) const {
        return eta * (cs.dot(ct) * Mat<Dim>::Identity() + ct * cs.transpose()) +
               (zeta - 2.0 * eta / Dim) * cs * ct.transpose();
    }
};

template <int Dim>
Mat<Dim> symmetric(const Mat<Dim>& L) { return 0.5 * (L + L.transpose()); }

void check_inputs(const GradientStencil& st, const ConstMatrixRef* v, const ConstVectorRef& w) {
    if (v) {
        require(v->rows() == st.dim && v->cols() == st.particles,
                "dissipation: velocities must be D x N for the stencil's particles");
    }
    require(w.size() == st.particles, "dissipation: need one weight per particle");
    for (int i = 0; i < st.particles; ++i) {
        require(std::isfinite(w[i]) && w[i] >= 0.0,
                "dissipation: weight of particle " + std::to_string(i) + " must be finite and >= 0");
    }
}

template <int Dim>
DissipationEvaluation evaluate(const DissipationParams& p, HeatingMode heating,
                               const GradientStencil& st, const ConstMatrixRef& v,
                               const ConstVectorRef& w) {
    const int n = st.particles;
    const Rheology<Dim> rheology{p.eta, p.zeta};
    DissipationEvaluation out;
    out.per_particle = Vector::Zero(n);
    out.weight_sensitivity = Vector::Zero(n);
    out.form = Vector::Zero(n);
    out.stress = Matrix::Zero(Dim * Dim, n);
    Matrix dD_dv = Matrix::Zero(Dim, n);
    LocalStencil<Dim> local;
    for (int i = 0; i < n; ++i) {
        const double chi = st.confidence[i];
        if (chi <= 0.0) continue;
        local.gather(st, i);
        const Mat<Dim> S = symmetric<Dim>(local.gradient(v));
        const Mat<Dim> sigma = rheology.stress(S);
        const double Q = rheology.form(S);
        const double weight = w[i] * chi;
        out.form[i] = Q;
        out.weight_sensitivity[i] = chi * Q;
        out.per_particle[i] = weight * Q;
        Eigen::Map<Mat<Dim>>(out.stress.col(i).data()) = sigma;
        for (int s = 0; s < local.size(); ++s) dD_dv.col(local.particle[s]) += weight * (sigma * local.coeff[s]);
    }
    out.total = out.per_particle.sum();
    out.forces = -dD_dv;
    if (heating == HeatingMode::Local)
        out.heating = 2.0 * out.per_particle;
    else
        out.heating = (v.array() * dD_dv.array()).colwise().sum().transpose();
    return out;
}

/// Sorted particle columns of every particle row of C: all particles sharing a stencil.
std::vector<std::vector<int>> block_pattern(const GradientStencil& st) {
    std::vector<std::vector<int>> cols(st.particles);
    for (int i = 0; i < st.particles; ++i) {
        std::vector<int> members{i};
        for (std::int64_t e = st.offsets[i]; e < st.offsets[i + 1]; ++e) members.push_back(st.neighbors[e]);
        for (int a : members) cols[a].insert(cols[a].end(), members.begin(), members.end());
    }
    for (auto& c : cols) {
        std::sort(c.begin(), c.end());
        c.erase(std::unique(c.begin(), c.end()), c.end());
    }
    return cols;
}

template <int Dim>
CsrMatrix assemble_matrix(const DissipationParams& p, const GradientStencil& st, const ConstVectorRef& w) {
    const std::vector<std::vector<int>> cols = block_pattern(st);
    CsrMatrix C;
    C.rows = C.cols = std::int64_t(st.particles) * Dim;
    C.row_start.assign(C.rows + 1, 0);
    for (int k = 0; k < st.particles; ++k)
        for (int a = 0; a < Dim; ++a) {
            const std::int64_t row = std::int64_t(k) * Dim + a;
            C.row_start[row + 1] = C.row_start[row] + std::int64_t(cols[k].size()) * Dim;
        }
    C.col_index.resize(C.row_start.back());
    C.values.assign(C.row_start.back(), 0.0);
    for (int k = 0; k < st.particles; ++k)
        for (int a = 0; a < Dim; ++a) {
            std::int64_t pos = C.row_start[std::int64_t(k) * Dim + a];
            for (int l : cols[k])
                for (int b = 0; b < Dim; ++b) C.col_index[pos++] = std::int64_t(l) * Dim + b;
        }
    const Rheology<Dim> rheology{p.eta, p.zeta};
    LocalStencil<Dim> local;
    for (int i = 0; i < st.particles; ++i) {
        const double weight = w[i] * st.confidence[i];
        if (weight <= 0.0) continue;
        local.gather(st, i);
        for (int s = 0; s < local.size(); ++s) {
            const int k = local.particle[s];
            for (int t = 0; t < local.size(); ++t) {
                const int l = local.particle[t];
                const auto where = std::lower_bound(cols[k].begin(), cols[k].end(), l) - cols[k].begin();
                const Mat<Dim> block = weight * rheology.block(local.coeff[s], local.coeff[t]);
                for (int a = 0; a < Dim; ++a) {
                    const std::int64_t base = C.row_start[std::int64_t(k) * Dim + a] + where * Dim;
                    for (int b = 0; b < Dim; ++b) C.values[base + b] += block(a, b);
                }
            }
        }
    }
    return C;
}

/// Derivatives of particle i's contributions w.r.t. the positions of its stencil members.
/// JF(s, t) = d(-dD_i/dv_k(s)) / dx_k(t); JQ(s, t) = d q_k(s) / dx_k(t) (q's share from D_i).
template <int Dim>
struct PositionBlocks {
    int members = 0;
    std::vector<Mat<Dim>> force;
    std::vector<Vec<Dim>> heat;

    void reset(int m) {
        members = m;
        force.assign(std::size_t(m) * m, Mat<Dim>::Zero());
        heat.assign(std::size_t(m) * m, Vec<Dim>::Zero());
    }
    Mat<Dim>& F(int s, int t) { return force[std::size_t(s) * members + t]; }
    Vec<Dim>& Q(int s, int t) { return heat[std::size_t(s) * members + t]; }
};

/// Fills @p blocks for particle i by differentiating along each component of each d_ij.
/// Because particle i sees positions only through d_ij = x_j - x_i, d/dx_j = d/dd_ij and
/// d/dx_i = -sum_j d/dd_ij.
template <int Dim>
void position_blocks(const DissipationParams& p, HeatingMode heating, const GradientStencil& st,
                     const LocalStencil<Dim>& local, const ConstMatrixRef& v, double w_i, int i,
                     PositionBlocks<Dim>& blocks) {
    const Rheology<Dim> rheology{p.eta, p.zeta};
    const Mat<Dim> Ainv = Eigen::Map<const Mat<Dim>>(st.inverse_moment.col(i).data());
    const double trace = st.moment_trace[i];
    const double rho = st.isotropy[i];
    const double weight = w_i * st.confidence[i];
    const Mat<Dim> L = local.gradient(v);
    const Mat<Dim> S = symmetric<Dim>(L);
    const Mat<Dim> sigma = rheology.stress(S);
    const double Q = rheology.form(S);
    const Vec<Dim> vi = v.col(i);
    const int members = local.size();
    blocks.reset(members);
    for (int m = 1; m < members; ++m) {
        const std::int64_t entry = st.offsets[i] + m - 1;
        const Vec<Dim> d = st.displacement.col(entry);
        const double r = d.norm();
        const double phi = st.weight[entry];
        const Vec<Dim> u = Vec<Dim>(v.col(local.particle[m])) - vi;
        for (int e = 0; e < Dim; ++e) {
            const double dphi = st.weight_slope[entry] * d[e] / r;
            Mat<Dim> dA = dphi * d * d.transpose();
            dA.col(e) += phi * d;
            dA.row(e) += phi * d.transpose();
            Vec<Dim> source = dphi * d;
            source[e] += phi;
            const Vec<Dim> h = Ainv * source;            // change of g_im beyond the A^-1 term
            const Mat<Dim> M = Ainv * dA;                 // d(A^-1) = -M A^-1
            const double drho = rho * (M.trace() - Dim * dA.trace() / trace);
            const double dweight = w_i * st.confidence_slope[i] * drho;
            const Mat<Dim> dS = symmetric<Dim>(-L * M.transpose() + u * h.transpose());
            const Mat<Dim> dsigma = rheology.stress(dS);
            for (int s = 0; s < members; ++s) {
                Vec<Dim> dc = -M * local.coeff[s];
                if (s == m) dc += h;
                if (s == 0) dc -= h;
                const Vec<Dim> dP = dweight * (sigma * local.coeff[s]) +
                                    weight * (dsigma * local.coeff[s] + sigma * dc);
                blocks.F(s, m).col(e) -= dP;
                blocks.F(s, 0).col(e) += dP;
                if (heating == HeatingMode::Paper) {
                    const double dq = Vec<Dim>(v.col(local.particle[s])).dot(dP);
                    blocks.Q(s, m)[e] += dq;
                    blocks.Q(s, 0)[e] -= dq;
                }
            }
            if (heating == HeatingMode::Local) {
                const double dq = 2.0 * (dweight * Q + weight * sigma.cwiseProduct(dS).sum());
                blocks.Q(0, m)[e] += dq;
                blocks.Q(0, 0)[e] -= dq;
            }
        }
    }
}

template <int Dim>
void jacobian(const DissipationParams& p, HeatingMode heating, const GradientStencil& st,
              const ConstMatrixRef& v, const ConstVectorRef& w, JacobianSink& sink) {
    const Rheology<Dim> rheology{p.eta, p.zeta};
    LocalStencil<Dim> local;
    PositionBlocks<Dim> blocks;
    Matrix dD_dv = Matrix::Zero(Dim, st.particles);
    for (int i = 0; i < st.particles; ++i) {
        if (st.confidence[i] <= 0.0 || w[i] <= 0.0) continue;
        const double weight = w[i] * st.confidence[i];
        local.gather(st, i);
        const Mat<Dim> sigma = rheology.stress(symmetric<Dim>(local.gradient(v)));
        const int members = local.size();
        for (int s = 0; s < members; ++s) {
            const int k = local.particle[s];
            const Vec<Dim> Ps = weight * (sigma * local.coeff[s]);  // dD_i / dv_k
            dD_dv.col(k) += Ps;
            if (heating == HeatingMode::Local) {
                const Vec<Dim> row = 2.0 * Ps;
                sink.add(Output::Heat, Block::Velocity, i, k, row.data());
            }
            for (int t = 0; t < members; ++t) {
                const int l = local.particle[t];
                const Mat<Dim> C = weight * rheology.block(local.coeff[s], local.coeff[t]);
                const Mat<Dim> minusC = -C;
                sink.add(Output::Force, Block::Velocity, k, l, minusC.data());
                if (heating == HeatingMode::Paper) {
                    const Vec<Dim> row = C.transpose() * Vec<Dim>(v.col(k));  // v_k^T C_kl
                    sink.add(Output::Heat, Block::Velocity, k, l, row.data());
                }
            }
        }
        position_blocks<Dim>(p, heating, st, local, v, w[i], i, blocks);
        for (int s = 0; s < members; ++s)
            for (int t = 0; t < members; ++t) {
                sink.add(Output::Force, Block::Position, local.particle[s], local.particle[t],
                         blocks.F(s, t).data());
                if (heating == HeatingMode::Paper || s == 0)
                    sink.add(Output::Heat, Block::Position, local.particle[s], local.particle[t],
                             blocks.Q(s, t).data());
            }
    }
    if (heating == HeatingMode::Paper) {
        // q_k = v_k . dD/dv_k also changes with v_k directly.
        for (int k = 0; k < st.particles; ++k) {
            const Vec<Dim> row = dD_dv.col(k);
            sink.add(Output::Heat, Block::Velocity, k, k, row.data());
        }
    }
}

template <int Dim>
void weight_chain(HeatingMode heating, const GradientStencil& st, const DissipationEvaluation& ev,
                  const ConstMatrixRef& v, int i, Block var, int m, const double* dw, JacobianSink& sink) {
    const double chi = st.confidence[i];
    if (chi <= 0.0) return;
    const int columns = var == Block::Temperature ? 1 : Dim;
    const Eigen::Map<const Eigen::RowVectorXd> dw_row(dw, columns);
    const Mat<Dim> sigma = Eigen::Map<const Mat<Dim>>(ev.stress.col(i).data());
    LocalStencil<Dim> local;
    local.gather(st, i);
    for (int s = 0; s < local.size(); ++s) {
        const int k = local.particle[s];
        const Vec<Dim> dP = chi * (sigma * local.coeff[s]);  // d(dD/dv_k) / dw_i
        const Eigen::MatrixXd force = -dP * dw_row;
        sink.add(Output::Force, var, k, m, force.data());
        if (heating == HeatingMode::Paper) {
            const Eigen::RowVectorXd heat = Vec<Dim>(v.col(k)).dot(dP) * dw_row;
            sink.add(Output::Heat, var, k, m, heat.data());
        }
    }
    if (heating == HeatingMode::Local) {
        const Eigen::RowVectorXd heat = 2.0 * ev.weight_sensitivity[i] * dw_row;
        sink.add(Output::Heat, var, i, m, heat.data());
    }
}

}  // namespace

Vector dissipation_weights(DissipationWeight kind, const ConstVectorRef& potential_shares, double V0) {
    if (kind == DissipationWeight::Unit) return Vector::Constant(potential_shares.size(), V0);
    return potential_shares.cwiseAbs();
}

DissipationEvaluation evaluate_dissipation(const DissipationParams& params, HeatingMode heating,
                                           const GradientStencil& stencil,
                                           const ConstMatrixRef& velocities,
                                           const ConstVectorRef& weights) {
    check_inputs(stencil, &velocities, weights);
    if (stencil.dim == 2) return evaluate<2>(params, heating, stencil, velocities, weights);
    return evaluate<3>(params, heating, stencil, velocities, weights);
}

CsrMatrix dissipation_matrix(const DissipationParams& params, const GradientStencil& stencil,
                             const ConstVectorRef& weights) {
    check_inputs(stencil, nullptr, weights);
    if (stencil.dim == 2) return assemble_matrix<2>(params, stencil, weights);
    return assemble_matrix<3>(params, stencil, weights);
}

void add_dissipation_jacobian(const DissipationParams& params, HeatingMode heating,
                              const GradientStencil& stencil, const ConstMatrixRef& velocities,
                              const ConstVectorRef& weights, JacobianSink& sink) {
    check_inputs(stencil, &velocities, weights);
    if (stencil.dim == 2)
        jacobian<2>(params, heating, stencil, velocities, weights, sink);
    else
        jacobian<3>(params, heating, stencil, velocities, weights, sink);
}

void add_weight_chain_rule(HeatingMode heating, const GradientStencil& stencil,
                           const DissipationEvaluation& evaluation,
                           const ConstMatrixRef& velocities, int i, Block var, int m,
                           const double* dw_dvar, JacobianSink& sink) {
    require(i >= 0 && i < stencil.particles && m >= 0 && m < stencil.particles,
            "dissipation: weight chain rule particle index out of range");
    if (stencil.dim == 2)
        weight_chain<2>(heating, stencil, evaluation, velocities, i, var, m, dw_dvar, sink);
    else
        weight_chain<3>(heating, stencil, evaluation, velocities, i, var, m, dw_dvar, sink);
}

}  // namespace mesotherm
