#include "mesotherm/physics/velocity_gradient.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "mesotherm/error.hpp"
#include "mesotherm/pair_geometry.hpp"
#include "core/threading.hpp"

namespace mesotherm {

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

/// Sizes @p m for @p rows x @p cols, allocating only when the size changes.
void fit(Matrix& m, Eigen::Index rows, Eigen::Index cols) {
    if (m.rows() != rows || m.cols() != cols) m.resize(rows, cols);
}
void fit(Vector& v, Eigen::Index size) {
    if (v.size() != size) v.resize(size);
}

/// Per-entry arrays hold at least @p needed entries, with an eighth to spare when they grow, and
/// never shrink: a refill allocates only when the stencils grew past that.
std::int64_t entry_capacity(std::int64_t current, std::int64_t needed) {
    return current >= needed ? current : needed + needed / 8;
}

/// Entries within the support, compacted per particle: counts, offsets, then the entries.
/// With @p members (a compact stencil) the per-entry arrays are sized to the members; without,
/// to the full list.
template <int Dim>
void collect_neighbours(const PairGeometry& g, const std::vector<char>* members, GradientStencil& st) {
    const int n = st.particles;
    const auto member = [&](std::int64_t e) { return g.distance[e] < st.support && (!members || (*members)[e]); };
    st.offsets.resize(n + 1);
    st.offsets[0] = 0;
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        std::int64_t count = 0;
        for (std::int64_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) count += member(e);
        st.offsets[i + 1] = count;
    }
    for (int i = 0; i < n; ++i) st.offsets[i + 1] += st.offsets[i];
    // Sized to the stencil entries (about half the list's in 3D), not to the list.
    const std::int64_t capacity = entry_capacity(std::int64_t(st.neighbors.size()), st.offsets[n]);
    st.neighbors.resize(capacity);
    st.list_entry.resize(capacity);
    st.reverse.resize(capacity);
    st.stencil_entry.resize(g.entries());
    fit(st.displacement, Dim, capacity);
    fit(st.weight, capacity);
    fit(st.weight_slope, capacity);
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i) {
        std::int64_t c = st.offsets[i];
        for (std::int64_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
            const double r = g.distance[e];
            if (!member(e)) {
                st.stencil_entry[e] = -1;
                continue;
            }
            st.stencil_entry[e] = c;
            st.list_entry[c] = e;
            st.neighbors[c] = g.neighbors[e];
            for (int a = 0; a < Dim; ++a) st.displacement(a, c) = g.displacement[e * Dim + a];
            st.weight[c] = compact_bump(r, st.support);
            st.weight_slope[c] = compact_bump_derivative(r, st.support);
            ++c;
        }
    }
    // Distances are symmetric to the bit, so (j, i) is in j's stencil whenever (i, j) is in i's.
#pragma omp parallel for schedule(static) if (worth_threading(n))
    for (int i = 0; i < n; ++i)
        for (std::int64_t c = st.offsets[i]; c < st.offsets[i + 1]; ++c)
            st.reverse[c] = st.stencil_entry[g.reverse[st.list_entry[c]]];
}

template <int Dim>
double power_of_dim(double x) {
    return Dim == 2 ? x * x : x * x * x;
}

/// Moment, isotropy, confidence and coefficients of every particle, for a fixed dimension.
template <int Dim>
void fit_moments(const DissipationParams& params, GradientStencil& st) {
    using Mat = Eigen::Matrix<double, Dim, Dim>;
    using Vec = Eigen::Matrix<double, Dim, 1>;
    const double band = params.isotropy_full - params.isotropy_floor;
#pragma omp parallel for schedule(static) if (worth_threading(st.particles))
    for (int i = 0; i < st.particles; ++i) {
        Mat A = Mat::Zero();
        for (std::int64_t e = st.offsets[i]; e < st.offsets[i + 1]; ++e) {
            const Vec d = st.displacement.col(e);
            A.noalias() += st.weight[e] * d * d.transpose();
        }
        const double trace = A.trace();
        double rho = 0.0;
        if (trace > 0.0) rho = std::max(0.0, A.determinant() / power_of_dim<Dim>(trace / Dim));
        const double t = (rho - params.isotropy_floor) / band;
        st.moment_trace[i] = trace;
        st.isotropy[i] = rho;
        st.confidence[i] = smooth_step(t);
        st.confidence_slope[i] = smooth_step_derivative(t) / band;
        if (st.confidence[i] <= 0.0) {  // unresolved: A_i^-1 and g_ij are zero
            st.inverse_moment.col(i).setZero();
            st.coefficient_sum.col(i).setZero();
            for (std::int64_t e = st.offsets[i]; e < st.offsets[i + 1]; ++e) st.coefficient.col(e).setZero();
            continue;
        }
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

template <int Dim>
void fill_stencil(const PairGeometry& pairs, const DissipationParams& params, const std::vector<char>* members,
                  GradientStencil& st) {
    collect_neighbours<Dim>(pairs, members, st);
    const std::int64_t capacity = static_cast<std::int64_t>(st.neighbors.size());
    fit(st.coefficient, Dim, capacity);
    fit(st.coefficient_sum, Dim, st.particles);
    fit(st.inverse_moment, Dim * Dim, st.particles);
    fit(st.moment_trace, st.particles);
    fit(st.isotropy, st.particles);
    fit(st.confidence, st.particles);
    fit(st.confidence_slope, st.particles);
    fit_moments<Dim>(params, st);
}

}  // namespace

namespace {

void fill_any(const PairGeometry& pairs, const DissipationParams& params, double r0, const std::vector<char>* members,
              GradientStencil& st) {
    st.dim = pairs.dim;
    st.particles = pairs.particles;
    st.support = params.radius * r0;
    require(pairs.range >= st.support * (1.0 - 1e-12),
            "velocity gradient: the pair geometry's range is shorter than the dissipation radius");
    require(!members || std::int64_t(members->size()) == pairs.entries(),
            "velocity gradient: need one member flag per entry of the pair geometry");
    if (st.dim == 2)
        fill_stencil<2>(pairs, params, members, st);
    else
        fill_stencil<3>(pairs, params, members, st);
}

}  // namespace

void fill_gradient_stencil(const PairGeometry& pairs, const DissipationParams& params, double r0,
                           GradientStencil& st) {
    fill_any(pairs, params, r0, nullptr, st);
}

void fill_gradient_stencil(const PairGeometry& pairs, const DissipationParams& params, double r0,
                           const std::vector<char>& members, GradientStencil& st) {
    fill_any(pairs, params, r0, &members, st);
}

GradientStencil build_gradient_stencil(const Box& box, const ConstMatrixRef& positions,
                                       const NeighborList& neighbors,
                                       const DissipationParams& params, double r0) {
    params.validate();
    require(r0 > 0.0 && std::isfinite(r0), "velocity gradient: r0 must be positive");
    require(positions.rows() == box.dim, "velocity gradient: positions must have D rows");
    const double support = params.radius * r0;
    require(neighbors.cutoff() >= support * (1.0 - 1e-12),
            "velocity gradient: neighbour cutoff " + std::to_string(neighbors.cutoff()) +
                " is shorter than the dissipation radius " + std::to_string(support));
    require(static_cast<Eigen::Index>(neighbors.full_offsets().size()) == positions.cols() + 1,
            "velocity gradient: neighbour list was not built for these particles");
    PairGeometryBuffer geometry;
    geometry.build(box, neighbors, positions, support);
    GradientStencil st;
    fill_gradient_stencil(geometry.view(), params, r0, st);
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
