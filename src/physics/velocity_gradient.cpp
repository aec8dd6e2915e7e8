#include "mesotherm/physics/velocity_gradient.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "mesotherm/error.hpp"

namespace mesotherm {

double compact_bump(double r, double support) {
    if (r >= support) return 0.0;
    const double s = 1.0 - (r / support) * (r / support);
    return s * s * s;
}

double compact_bump_derivative(double r, double support) {
    if (r >= support) return 0.0;
    const double q = r / support;
    const double s = 1.0 - q * q;
    return -6.0 * q * s * s / support;
}

double smooth_step(double t) {
    if (t <= 0.0) return 0.0;
    if (t >= 1.0) return 1.0;
    return t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
}

double smooth_step_derivative(double t) {
    if (t <= 0.0 || t >= 1.0) return 0.0;
    const double s = t * (1.0 - t);
    return 30.0 * s * s;
}

namespace {

/// Collects every neighbour within the support, with its displacement and weight.
/// Arrays are sized for every listed pair first and trimmed once: no reallocation per entry.
void collect_neighbours(const Box& box, const ConstMatrixRef& x, const NeighborList& list,
                        GradientStencil& st) {
    const int dim = st.dim;
    const int n = st.particles;
    const auto listed = static_cast<Eigen::Index>(list.full_indices().size());
    st.offsets.assign(n + 1, 0);
    st.neighbors.resize(listed);
    st.displacement.resize(dim, listed);
    st.weight.resize(listed);
    st.weight_slope.resize(listed);
    Eigen::Index entries = 0;
    for (int i = 0; i < n; ++i) {
        for (std::int64_t e = list.full_offsets()[i]; e < list.full_offsets()[i + 1]; ++e) {
            const int j = list.full_indices()[e];
            const Vec3 d = box.displacement(x.col(i).data(), x.col(j).data());
            const double r = d.norm();  // entries past dim are zero
            if (r >= st.support || r <= 0.0) continue;
            st.neighbors[entries] = j;
            for (int a = 0; a < dim; ++a) st.displacement(a, entries) = d[a];
            st.weight[entries] = compact_bump(r, st.support);
            st.weight_slope[entries] = compact_bump_derivative(r, st.support);
            ++entries;
        }
        st.offsets[i + 1] = entries;
    }
    st.neighbors.resize(entries);
    st.displacement.conservativeResize(dim, entries);
    st.weight.conservativeResize(entries);
    st.weight_slope.conservativeResize(entries);
}

/// Moment, isotropy, confidence and coefficients of every particle, for a fixed dimension.
template <int Dim>
void fit_moments(const DissipationParams& params, GradientStencil& st) {
    using Mat = Eigen::Matrix<double, Dim, Dim>;
    using Vec = Eigen::Matrix<double, Dim, 1>;
    const double band = params.isotropy_full - params.isotropy_floor;
    for (int i = 0; i < st.particles; ++i) {
        Mat A = Mat::Zero();
        for (std::int64_t e = st.offsets[i]; e < st.offsets[i + 1]; ++e) {
            const Vec d = st.displacement.col(e);
            A.noalias() += st.weight[e] * d * d.transpose();
        }
        const double trace = A.trace();
        double rho = 0.0;
        if (trace > 0.0) rho = std::max(0.0, A.determinant() / std::pow(trace / Dim, Dim));
        const double t = (rho - params.isotropy_floor) / band;
        st.moment_trace[i] = trace;
        st.isotropy[i] = rho;
        st.confidence[i] = smooth_step(t);
        st.confidence_slope[i] = smooth_step_derivative(t) / band;
        if (st.confidence[i] <= 0.0) continue;  // unresolved: A_i^-1 and g_ij stay zero
        // rho >= floor > 0 here, so A is safely invertible (condition number < D / floor).
        const Mat Ainv = A.inverse();
        Eigen::Map<Mat>(st.inverse_moment.col(i).data()) = Ainv;
        Vec G = Vec::Zero();
        for (std::int64_t e = st.offsets[i]; e < st.offsets[i + 1]; ++e) {
            const Vec g = st.weight[e] * (Ainv * Vec(st.displacement.col(e)));
            st.coefficient.col(e) = g;
            G += g;
        }
        st.coefficient_sum.col(i) = G;
    }
}

}  // namespace

GradientStencil build_gradient_stencil(const Box& box, const ConstMatrixRef& positions,
                                       const NeighborList& neighbors,
                                       const DissipationParams& params, double r0) {
    params.validate();
    require(r0 > 0.0 && std::isfinite(r0), "velocity gradient: r0 must be positive");
    require(positions.rows() == box.dim, "velocity gradient: positions must have D rows");
    GradientStencil st;
    st.dim = box.dim;
    st.particles = static_cast<int>(positions.cols());
    st.support = params.radius * r0;
    require(neighbors.cutoff() >= st.support * (1.0 - 1e-12),
            "velocity gradient: neighbour cutoff " + std::to_string(neighbors.cutoff()) +
                " is shorter than the dissipation radius " + std::to_string(st.support));
    require(static_cast<int>(neighbors.full_offsets().size()) == st.particles + 1,
            "velocity gradient: neighbour list was not built for these particles");
    collect_neighbours(box, positions, neighbors, st);
    const int dim = st.dim;
    const auto entries = static_cast<Eigen::Index>(st.neighbors.size());
    st.coefficient = Matrix::Zero(dim, entries);
    st.coefficient_sum = Matrix::Zero(dim, st.particles);
    st.inverse_moment = Matrix::Zero(dim * dim, st.particles);
    st.moment_trace = Vector::Zero(st.particles);
    st.isotropy = Vector::Zero(st.particles);
    st.confidence = Vector::Zero(st.particles);
    st.confidence_slope = Vector::Zero(st.particles);
    if (dim == 2)
        fit_moments<2>(params, st);
    else
        fit_moments<3>(params, st);
    return st;
}

Matrix velocity_gradients(const GradientStencil& st, const ConstMatrixRef& v) {
    require(v.rows() == st.dim && v.cols() == st.particles,
            "velocity gradient: velocities must be D x N for the stencil's particles");
    const int dim = st.dim;
    Matrix L = Matrix::Zero(dim * dim, st.particles);
    for (int i = 0; i < st.particles; ++i) {
        if (st.confidence[i] <= 0.0) continue;
        Eigen::Map<Eigen::MatrixXd> Li(L.col(i).data(), dim, dim);
        for (std::int64_t e = st.offsets[i]; e < st.offsets[i + 1]; ++e) {
            const int j = st.neighbors[e];
            Li.noalias() += (v.col(j) - v.col(i)) * st.coefficient.col(e).transpose();
        }
    }
    return L;
}

Matrix strain_rates(const Matrix& gradients, int dim) {
    Matrix S(gradients.rows(), gradients.cols());
    for (Eigen::Index i = 0; i < gradients.cols(); ++i) {
        Eigen::Map<const Eigen::MatrixXd> L(gradients.col(i).data(), dim, dim);
        Eigen::Map<Eigen::MatrixXd>(S.col(i).data(), dim, dim) = 0.5 * (L + L.transpose());
    }
    return S;
}

}  // namespace mesotherm
