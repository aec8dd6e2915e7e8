// The friction matrix C(x) of the dissipation, row by row (owner computes): what the
// preconditioner's velocity block needs, threaded without write conflicts.

#include <Eigen/Dense>

#include "mesotherm/error.hpp"
#include "mesotherm/physics/dissipation.hpp"
#include "physics/rheology.hpp"
#include "core/threading.hpp"

namespace mesotherm {
namespace {

template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;
template <int Dim>
using Mat = Eigen::Matrix<double, Dim, Dim>;

/// Adds weight_i times the blocks (k, l) of stencil i, for all its members l, to row k, whose
/// coefficient in that stencil is @p ck.
template <int Dim>
void add_stencil_row(const Rheology<Dim>& rheology, const GradientStencil& st, int i, double weight,
                     const Vec<Dim>& ck, int k, JacobianSink& sink) {
    const auto add = [&](int l, const Vec<Dim>& cl) {
        const Mat<Dim> minus_block = -weight * rheology.block(ck, cl);
        sink.add(Output::Force, Block::Velocity, k, l, minus_block.data());
    };
    add(i, -Vec<Dim>(st.coefficient_sum.col(i)));
    for (std::int64_t e = st.offsets[i]; e < st.offsets[i + 1]; ++e) add(st.neighbors[e], st.coefficient.col(e));
}

template <int Dim>
void friction_rows(const DissipationParams& p, const GradientStencil& st, const ConstVectorRef& w, JacobianSink& sink) {
    const int n = st.particles;
    const auto weight_of = [&](int i) { return st.confidence[i] > 0.0 ? w[i] * st.confidence[i] : 0.0; };
    const auto row = [&](int k) {
        // k's own stencil, then each stencil k belongs to (k in stencil(j) exactly when j is in k's).
        if (const double weight = weight_of(k); weight > 0.0)
            add_stencil_row<Dim>(rheology_of<Dim>(p, k), st, k, weight, -Vec<Dim>(st.coefficient_sum.col(k)), k, sink);
        for (std::int64_t e = st.offsets[k]; e < st.offsets[k + 1]; ++e) {
            const int j = st.neighbors[e];
            if (const double weight = weight_of(j); weight > 0.0)
                add_stencil_row<Dim>(rheology_of<Dim>(p, j), st, j, weight, st.coefficient.col(st.reverse[e]), k, sink);
        }
    };
    if (sink.concurrent_rows()) {
#pragma omp parallel for schedule(dynamic, 256) if (worth_threading(n))
        for (int k = 0; k < n; ++k) row(k);
    } else {
        for (int k = 0; k < n; ++k) row(k);
    }
}

}  // namespace

void add_friction_rows(const DissipationParams& params, const GradientStencil& stencil, const ConstVectorRef& weights,
                       JacobianSink& sink) {
    require(weights.size() == stencil.particles, "dissipation: need one weight per particle");
    if (stencil.dim == 2)
        friction_rows<2>(params, stencil, weights, sink);
    else
        friction_rows<3>(params, stencil, weights, sink);
}

}  // namespace mesotherm
