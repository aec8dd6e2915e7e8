#include "mesotherm/physics/dissipation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mesotherm/error.hpp"
#include "physics/rheology.hpp"
#include "core/threading.hpp"

namespace mesotherm {
namespace {

template <int Dim> using Mat = Eigen::Matrix<double, Dim, Dim>;
template <int Dim> using Vec = Eigen::Matrix<double, Dim, 1>;

/// Particle i's stencil: itself (s = 0) then its neighbours, with the coefficients c_s of
/// L_i = sum_s v_k(s) c_s^T (c_0 = -G_i, c_s = g_ij), over storage that outlives the call.
template <int Dim>
struct LocalStencil {
    std::vector<int>& particle;
    std::vector<double>& storage;

    void gather(const GradientStencil& st, int i) {
        particle.assign(1, i);
        storage.resize(Dim);
        for (int a = 0; a < Dim; ++a) storage[a] = -st.coefficient_sum(a, i);
        for (std::int64_t e = st.offsets[i]; e < st.offsets[i + 1]; ++e) {
            particle.push_back(st.neighbors[e]);
            for (int a = 0; a < Dim; ++a) storage.push_back(st.coefficient(a, e));
        }
    }
    int size() const { return static_cast<int>(particle.size()); }
    Vec<Dim> coeff(int s) const { return Eigen::Map<const Vec<Dim>>(storage.data() + std::size_t(s) * Dim); }

    Mat<Dim> gradient(const ConstMatrixRef& v) const {
        Mat<Dim> L = Mat<Dim>::Zero();
        for (int s = 0; s < size(); ++s) L.noalias() += Vec<Dim>(v.col(particle[s])) * coeff(s).transpose();
        return L;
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
        if (!(std::isfinite(w[i]) && w[i] >= 0.0)) {
            throw Error("dissipation: weight of particle " + std::to_string(i) + " must be finite and >= 0");
        }
    }
}

void fit(Vector& x, Eigen::Index n) {
    if (x.size() != n) x.resize(n);
}
void fit(Matrix& x, Eigen::Index rows, Eigen::Index cols) {
    if (x.rows() != rows || x.cols() != cols) x.resize(rows, cols);
}

/// Owner computes in two passes: each particle's strain rate and stress, then each particle
/// gathers dD/dv_k from every stencil it belongs to (through the reverse entries).
template <int Dim>
void evaluate(const DissipationParams& p, HeatingMode heating, const GradientStencil& st, const ConstMatrixRef& v,
              const ConstVectorRef& w, DissipationEvaluation& out) {
    const int n = st.particles;
    require_that(p.particle_eta.empty() || p.particle_eta.size() == std::size_t(n), [&] {
        return "dissipation: particle_eta has " + std::to_string(p.particle_eta.size()) + " entries for " +
               std::to_string(n) + " particles";
    });
    fit(out.per_particle, n);
    fit(out.weight_sensitivity, n);
    fit(out.form, n);
    fit(out.heating, n);
    fit(out.stress, Dim * Dim, n);
    fit(out.forces, Dim, n);
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        const double chi = st.confidence[i];
        Eigen::Map<Mat<Dim>> sigma_out(out.stress.col(i).data());
        if (chi <= 0.0) {
            out.form[i] = out.weight_sensitivity[i] = out.per_particle[i] = 0.0;
            sigma_out.setZero();
            continue;
        }
        const Vec<Dim> vi = v.col(i);
        Mat<Dim> L = -vi * Vec<Dim>(st.coefficient_sum.col(i)).transpose();
        for (std::int64_t e = st.offsets[i]; e < st.offsets[i + 1]; ++e)
            L.noalias() += Vec<Dim>(v.col(st.neighbors[e])) * Vec<Dim>(st.coefficient.col(e)).transpose();
        const Mat<Dim> S = symmetric<Dim>(L);
        const Rheology<Dim> rheology = rheology_of<Dim>(p, i);
        const double Q = rheology.form(S);
        out.form[i] = Q;
        out.weight_sensitivity[i] = chi * Q;
        out.per_particle[i] = w[i] * chi * Q;
        sigma_out = rheology.stress(S);
    }
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int k = 0; k < n; ++k) {
        Vec<Dim> P = Vec<Dim>::Zero();
        const double weight_k = w[k] * st.confidence[k];
        if (weight_k > 0.0) {
            P -= weight_k * (Eigen::Map<const Mat<Dim>>(out.stress.col(k).data()) *
                             Vec<Dim>(st.coefficient_sum.col(k)));
        }
        for (std::int64_t e = st.offsets[k]; e < st.offsets[k + 1]; ++e) {
            const int j = st.neighbors[e];
            const double weight_j = w[j] * st.confidence[j];
            if (weight_j <= 0.0) continue;
            P += weight_j * (Eigen::Map<const Mat<Dim>>(out.stress.col(j).data()) *
                             Vec<Dim>(st.coefficient.col(st.reverse[e])));
        }
        out.forces.col(k) = -P;
        out.heating[k] = heating == HeatingMode::Local ? 2.0 * out.per_particle[k] : Vec<Dim>(v.col(k)).dot(P);
    }
    double total = 0.0;
    for (int i = 0; i < n; ++i) total += out.per_particle[i];
    out.total = total;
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
    std::vector<int> members;
    std::vector<double> coefficients;
    LocalStencil<Dim> local{members, coefficients};
    for (int i = 0; i < st.particles; ++i) {
        const double weight = w[i] * st.confidence[i];
        if (weight <= 0.0) continue;
        const Rheology<Dim> rheology = rheology_of<Dim>(p, i);
        local.gather(st, i);
        for (int s = 0; s < local.size(); ++s) {
            const int k = local.particle[s];
            for (int t = 0; t < local.size(); ++t) {
                const int l = local.particle[t];
                const auto where = std::lower_bound(cols[k].begin(), cols[k].end(), l) - cols[k].begin();
                const Mat<Dim> block = weight * rheology.block(local.coeff(s), local.coeff(t));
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
    std::vector<double>& force;
    std::vector<double>& heat;
    int members = 0;

    void reset(int m) {
        members = m;
        force.assign(std::size_t(m) * m * Dim * Dim, 0.0);
        heat.assign(std::size_t(m) * m * Dim, 0.0);
    }
    Eigen::Map<Mat<Dim>> F(int s, int t) { return Eigen::Map<Mat<Dim>>(force.data() + (std::size_t(s) * members + t) * Dim * Dim); }
    Eigen::Map<Vec<Dim>> Q(int s, int t) { return Eigen::Map<Vec<Dim>>(heat.data() + (std::size_t(s) * members + t) * Dim); }
};

/// Fills @p blocks for particle i by differentiating along each component of each d_ij.
/// Because particle i sees positions only through d_ij = x_j - x_i, d/dx_j = d/dd_ij and
/// d/dx_i = -sum_j d/dd_ij.
template <int Dim>
void position_blocks(const DissipationParams& p, HeatingMode heating, const GradientStencil& st,
                     const LocalStencil<Dim>& local, const ConstMatrixRef& v, double w_i, int i,
                     PositionBlocks<Dim>& blocks) {
    const Rheology<Dim> rheology = rheology_of<Dim>(p, i);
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
                Vec<Dim> dc = -M * local.coeff(s);
                if (s == m) dc += h;
                if (s == 0) dc -= h;
                const Vec<Dim> dP = dweight * (sigma * local.coeff(s)) +
                                    weight * (dsigma * local.coeff(s) + sigma * dc);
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
              const ConstMatrixRef& v, const ConstVectorRef& w, DissipationJacobianWorkspace& work,
              JacobianSink& sink) {
    LocalStencil<Dim> local{work.members, work.coefficients};
    PositionBlocks<Dim> blocks{work.force_blocks, work.heat_blocks};
    Matrix& dD_dv = work.velocity_derivative;
    if (dD_dv.rows() != Dim || dD_dv.cols() != st.particles) dD_dv.resize(Dim, st.particles);
    dD_dv.setZero();
    const bool position_blocks_wanted =
        sink.wants(Output::Force, Block::Position) || sink.wants(Output::Heat, Block::Position);
    for (int i = 0; i < st.particles; ++i) {
        if (st.confidence[i] <= 0.0 || w[i] <= 0.0) continue;
        const double weight = w[i] * st.confidence[i];
        const Rheology<Dim> rheology = rheology_of<Dim>(p, i);
        local.gather(st, i);
        const Mat<Dim> sigma = rheology.stress(symmetric<Dim>(local.gradient(v)));
        const int members = local.size();
        for (int s = 0; s < members; ++s) {
            const int k = local.particle[s];
            const Vec<Dim> Ps = weight * (sigma * local.coeff(s));  // dD_i / dv_k
            dD_dv.col(k) += Ps;
            if (heating == HeatingMode::Local) {
                const Vec<Dim> row = 2.0 * Ps;
                sink.add(Output::Heat, Block::Velocity, i, k, row.data());
            }
            for (int t = 0; t < members; ++t) {
                const int l = local.particle[t];
                const Mat<Dim> C = weight * rheology.block(local.coeff(s), local.coeff(t));
                const Mat<Dim> minusC = -C;
                sink.add(Output::Force, Block::Velocity, k, l, minusC.data());
                if (heating == HeatingMode::Paper) {
                    const Vec<Dim> row = C.transpose() * Vec<Dim>(v.col(k));  // v_k^T C_kl
                    sink.add(Output::Heat, Block::Velocity, k, l, row.data());
                }
            }
        }
        if (!position_blocks_wanted) continue;
        position_blocks<Dim>(p, heating, st, local, v, w[i], i, blocks);
        for (int s = 0; s < members; ++s)
            for (int t = 0; t < members; ++t) {
                const Mat<Dim> F = blocks.F(s, t);
                sink.add(Output::Force, Block::Position, local.particle[s], local.particle[t], F.data());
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

/// Pass 1 of the product, particle i's own changes along the direction: M_i, h_ij, dS_i
/// and d(w_i chi_i). Pass 2 gathers, for each particle k, the change of every dD_i/dv_k
/// (dP = d(weight) sigma c + weight (d sigma c + sigma dc), dc = -M c + h) through the reverse
/// entries, so each thread writes only its own particles.
template <int Dim>
void product_changes(const GradientStencil& st, const ConstMatrixRef& v, const ConstVectorRef& w,
                     const ConstMatrixRef& dx, const ConstMatrixRef& dv, const ConstVectorRef& dw,
                     DissipationProductWorkspace& work) {
    const int n = st.particles;
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        Eigen::Map<Mat<Dim>> M(work.moment_change.col(i).data());
        Eigen::Map<Mat<Dim>> dstrain(work.strain_change.col(i).data());
        Eigen::Map<Vec<Dim>> h_sum(work.change_sum.col(i).data());
        M.setZero();
        dstrain.setZero();
        h_sum.setZero();
        work.weight_change[i] = 0.0;
        const double chi = st.confidence[i];
        if (chi <= 0.0) continue;
        const Mat<Dim> Ainv = Eigen::Map<const Mat<Dim>>(st.inverse_moment.col(i).data());
        const Vec<Dim> vi = v.col(i), dvi = dv.col(i), dxi = dx.col(i);
        Mat<Dim> L = -vi * Vec<Dim>(st.coefficient_sum.col(i)).transpose();
        Mat<Dim> Lu = -dvi * Vec<Dim>(st.coefficient_sum.col(i)).transpose();
        Mat<Dim> dA = Mat<Dim>::Zero();
        Mat<Dim> uh = Mat<Dim>::Zero();  // sum_j u_ij h_ij^T
        for (std::int64_t e = st.offsets[i]; e < st.offsets[i + 1]; ++e) {
            const int j = st.neighbors[e];
            const Vec<Dim> g = st.coefficient.col(e);
            L.noalias() += Vec<Dim>(v.col(j)) * g.transpose();
            Lu.noalias() += Vec<Dim>(dv.col(j)) * g.transpose();
            const Vec<Dim> d = st.displacement.col(e);
            const Vec<Dim> delta = Vec<Dim>(dx.col(j)) - dxi;
            const double phi = st.weight[e];
            const double dphi = st.weight_slope[e] * d.dot(delta) / d.norm();
            dA.noalias() += dphi * d * d.transpose() + phi * (delta * d.transpose() + d * delta.transpose());
            const Vec<Dim> h = Ainv * (dphi * d + phi * delta);
            Eigen::Map<Vec<Dim>>(work.entry_change.col(e).data()) = h;
            h_sum += h;
            uh.noalias() += (Vec<Dim>(v.col(j)) - vi) * h.transpose();
        }
        M = Ainv * dA;
        const double drho = st.isotropy[i] * (M.trace() - Dim * dA.trace() / st.moment_trace[i]);
        dstrain = symmetric<Dim>(Mat<Dim>(-L * M.transpose() + uh)) + symmetric<Dim>(Lu);
        work.weight_change[i] = w[i] * st.confidence_slope[i] * drho + dw[i] * chi;
    }
}

template <int Dim>
void product(const DissipationParams& p, HeatingMode heating, const GradientStencil& st, const ConstMatrixRef& v,
             const ConstVectorRef& w, const DissipationEvaluation& ev, const ConstMatrixRef& dx,
             const ConstMatrixRef& dv, const ConstVectorRef& dw, DissipationProductWorkspace& work,
             Eigen::Ref<Matrix> force, Eigen::Ref<Vector> heat) {
    const int n = st.particles;
    const std::int64_t entries = static_cast<std::int64_t>(st.coefficient.cols());
    fit(work.entry_change, Dim, entries);
    fit(work.change_sum, Dim, n);
    fit(work.moment_change, Dim * Dim, n);
    fit(work.strain_change, Dim * Dim, n);
    fit(work.weight_change, n);
    product_changes<Dim>(st, v, w, dx, dv, dw, work);
    // dP for member coefficient c of stencil i, with dc = -M_i c + extra.
    const auto change = [&](int i, const Vec<Dim>& c, const Vec<Dim>& extra) -> Vec<Dim> {
        const double weight = w[i] * st.confidence[i];
        const double dweight = work.weight_change[i];
        if (st.confidence[i] <= 0.0 || (weight <= 0.0 && dweight == 0.0)) return Vec<Dim>::Zero();
        const Mat<Dim> sigma = Eigen::Map<const Mat<Dim>>(ev.stress.col(i).data());
        const Mat<Dim> dsigma =
            rheology_of<Dim>(p, i).stress(Eigen::Map<const Mat<Dim>>(work.strain_change.col(i).data()));
        const Mat<Dim> M = Eigen::Map<const Mat<Dim>>(work.moment_change.col(i).data());
        return dweight * (sigma * c) + weight * (dsigma * c + sigma * (extra - M * c));
    };
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int k = 0; k < n; ++k) {
        Vec<Dim> dP = change(k, -Vec<Dim>(st.coefficient_sum.col(k)), -Vec<Dim>(work.change_sum.col(k)));
        for (std::int64_t e = st.offsets[k]; e < st.offsets[k + 1]; ++e) {
            const std::int64_t back = st.reverse[e];  // entry (j, k) of j's stencil
            dP += change(st.neighbors[e], st.coefficient.col(back), work.entry_change.col(back));
        }
        force.col(k) -= dP;
        if (heating == HeatingMode::Paper) {
            // q_k = v_k . P_k with P_k = -F_k.
            heat[k] += Vec<Dim>(v.col(k)).dot(dP) - Vec<Dim>(dv.col(k)).dot(Vec<Dim>(ev.forces.col(k)));
        } else {
            // q_k = 2 w_k chi_k Q(S_k): dq = 2 (d(weight) Q + weight sigma : dS).
            const double chi = st.confidence[k];
            if (chi <= 0.0) continue;
            const double sigma_dS = Eigen::Map<const Mat<Dim>>(ev.stress.col(k).data())
                                        .cwiseProduct(Eigen::Map<const Mat<Dim>>(work.strain_change.col(k).data()))
                                        .sum();
            heat[k] += 2.0 * (work.weight_change[k] * ev.form[k] + w[k] * chi * sigma_dS);
        }
    }
}

template <int Dim>
void weight_chain(HeatingMode heating, const GradientStencil& st, const DissipationEvaluation& ev,
                  const ConstMatrixRef& v, int i, Block var, int m, const double* dw, JacobianSink& sink) {
    const double chi = st.confidence[i];
    if (chi <= 0.0) return;
    const int columns = var == Block::Temperature ? 1 : Dim;
    using Row = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, 3>;
    using Block = Eigen::Matrix<double, Dim, Eigen::Dynamic, Eigen::ColMajor, Dim, 3>;
    const Row dw_row = Eigen::Map<const Row>(dw, columns);
    const Mat<Dim> sigma = Eigen::Map<const Mat<Dim>>(ev.stress.col(i).data());
    // Member s = 0 is i itself (coefficient -G_i), then i's stencil entries.
    auto add_member = [&](int k, const Vec<Dim>& coefficient) {
        const Vec<Dim> dP = chi * (sigma * coefficient);  // d(dD/dv_k) / dw_i
        const Block force = -dP * dw_row;
        sink.add(Output::Force, var, k, m, force.data());
        if (heating == HeatingMode::Paper) {
            const Row heat = Vec<Dim>(v.col(k)).dot(dP) * dw_row;
            sink.add(Output::Heat, var, k, m, heat.data());
        }
    };
    add_member(i, -Vec<Dim>(st.coefficient_sum.col(i)));
    for (std::int64_t e = st.offsets[i]; e < st.offsets[i + 1]; ++e) add_member(st.neighbors[e], st.coefficient.col(e));
    if (heating == HeatingMode::Local) {
        const Row heat = 2.0 * ev.weight_sensitivity[i] * dw_row;
        sink.add(Output::Heat, var, i, m, heat.data());
    }
}

}  // namespace

void add_dissipation_product(const DissipationParams& params, HeatingMode heating, const GradientStencil& stencil,
                             const ConstMatrixRef& velocities, const ConstVectorRef& weights,
                             const DissipationEvaluation& evaluation, const ConstMatrixRef& dx,
                             const ConstMatrixRef& dv, const ConstVectorRef& dw, DissipationProductWorkspace& work,
                             Eigen::Ref<Matrix> force, Eigen::Ref<Vector> heat) {
    const int n = stencil.particles, dim = stencil.dim;
    require(dx.rows() == dim && dx.cols() == n && dv.rows() == dim && dv.cols() == n && dw.size() == n &&
                force.rows() == dim && force.cols() == n && heat.size() == n,
            "dissipation product: direction and outputs must match the stencil's particles");
    if (dim == 2)
        product<2>(params, heating, stencil, velocities, weights, evaluation, dx, dv, dw, work, force, heat);
    else
        product<3>(params, heating, stencil, velocities, weights, evaluation, dx, dv, dw, work, force, heat);
}

Vector dissipation_weights(DissipationWeight kind, const ConstVectorRef& potential_shares, double V0) {
    if (kind == DissipationWeight::Unit) return Vector::Constant(potential_shares.size(), V0);
    return potential_shares.cwiseAbs();
}

void evaluate_dissipation(const DissipationParams& params, HeatingMode heating, const GradientStencil& stencil,
                          const ConstMatrixRef& velocities, const ConstVectorRef& weights,
                          DissipationEvaluation& out) {
    check_inputs(stencil, &velocities, weights);
    if (stencil.dim == 2)
        evaluate<2>(params, heating, stencil, velocities, weights, out);
    else
        evaluate<3>(params, heating, stencil, velocities, weights, out);
}

DissipationEvaluation evaluate_dissipation(const DissipationParams& params, HeatingMode heating,
                                           const GradientStencil& stencil,
                                           const ConstMatrixRef& velocities,
                                           const ConstVectorRef& weights) {
    DissipationEvaluation out;
    evaluate_dissipation(params, heating, stencil, velocities, weights, out);
    return out;
}

CsrMatrix dissipation_matrix(const DissipationParams& params, const GradientStencil& stencil,
                             const ConstVectorRef& weights) {
    check_inputs(stencil, nullptr, weights);
    if (stencil.dim == 2) return assemble_matrix<2>(params, stencil, weights);
    return assemble_matrix<3>(params, stencil, weights);
}

void add_dissipation_jacobian(const DissipationParams& params, HeatingMode heating,
                              const GradientStencil& stencil, const ConstMatrixRef& velocities,
                              const ConstVectorRef& weights, DissipationJacobianWorkspace& work, JacobianSink& sink) {
    check_inputs(stencil, &velocities, weights);
    if (stencil.dim == 2)
        jacobian<2>(params, heating, stencil, velocities, weights, work, sink);
    else
        jacobian<3>(params, heating, stencil, velocities, weights, work, sink);
}

void add_dissipation_jacobian(const DissipationParams& params, HeatingMode heating,
                              const GradientStencil& stencil, const ConstMatrixRef& velocities,
                              const ConstVectorRef& weights, JacobianSink& sink) {
    DissipationJacobianWorkspace work;
    add_dissipation_jacobian(params, heating, stencil, velocities, weights, work, sink);
}

void add_weight_chain_rule(HeatingMode heating, const GradientStencil& stencil,
                           const DissipationEvaluation& evaluation,
                           const ConstMatrixRef& velocities, int i, Block var, int m,
                           const double* dw_dvar, JacobianSink& sink) {
    if (i < 0 || i >= stencil.particles || m < 0 || m >= stencil.particles) {
        throw Error("dissipation: weight chain rule particle index out of range");
    }
    if (stencil.dim == 2)
        weight_chain<2>(heating, stencil, evaluation, velocities, i, var, m, dw_dvar, sink);
    else
        weight_chain<3>(heating, stencil, evaluation, velocities, i, var, m, dw_dvar, sink);
}

}  // namespace mesotherm
