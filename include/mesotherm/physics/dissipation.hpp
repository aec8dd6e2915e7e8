#pragma once
/// @file dissipation.hpp
/// @brief The dissipation function D(x, v), its forces, heating and exact derivatives (docs/theory.md, Part II sections 2-5).
///
/// D = sum_i D_i with D_i = w_i chi_i Q(S_i), Q(S) = eta |dev S|^2 + (zeta/2) (tr S)^2,
/// dev in D dimensions, S_i = sym L_i and chi_i the fit confidence of the GradientStencil.
/// D is quadratic in v: D = v^T C(x) v / 2 and F^d = -dD/dv = -C v with C symmetric PSD.
/// The weights w_i are an input (the model passes |particle i's share of the potential
/// energy|); their dependence on x and T is added by the model through add_weight_chain_rule().

#include <vector>

#include "mesotherm/physics/dissipation_params.hpp"
#include "mesotherm/physics/heat_params.hpp"
#include "mesotherm/physics/jacobian_sink.hpp"
#include "mesotherm/physics/velocity_gradient.hpp"
#include "mesotherm/sparse.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// Everything one evaluation of the dissipation produces.
struct DissipationEvaluation {
    double total = 0.0;           ///< D
    Vector per_particle;          ///< D_i
    Matrix forces;                ///< D x N: F^d = -dD/dv
    Vector heating;               ///< q_i for the requested HeatingMode (sums to 2 D)
    Vector weight_sensitivity;    ///< dD_i / dw_i = chi_i Q(S_i)
    Vector form;                  ///< Q(S_i), the dissipation per unit weight before chi_i
    Matrix stress;                ///< D*D x N: sigma_i = dQ/dS = 2 eta dev S_i + zeta tr S_i I
};

/// The weights w_i for @p kind: |potential_shares_i| or V0 for every particle.
Vector dissipation_weights(DissipationWeight kind, const ConstVectorRef& potential_shares, double V0);

/// Evaluates D, D_i, the dissipative forces and the heating q_i.
DissipationEvaluation evaluate_dissipation(const DissipationParams& params, HeatingMode heating,
                                           const GradientStencil& stencil,
                                           const ConstMatrixRef& velocities,
                                           const ConstVectorRef& weights);

/// Same, into @p out: allocation-free once @p out has the particle count. Owner computes,
/// threaded; any thread count gives the same bits.
void evaluate_dissipation(const DissipationParams& params, HeatingMode heating, const GradientStencil& stencil,
                          const ConstMatrixRef& velocities, const ConstVectorRef& weights,
                          DissipationEvaluation& out);

/// The friction matrix C(x) (N*D square, F^d = -C v) in CSR. Row and column of component c of
/// particle i is i*D + c, as in the velocity block of the state; the pattern couples particles
/// up to two support radii apart (every pair sharing a stencil), columns sorted.
CsrMatrix dissipation_matrix(const DissipationParams& params, const GradientStencil& stencil,
                             const ConstVectorRef& weights);

/// Adds the exact derivative blocks at fixed weights: Force w.r.t. Velocity (-C) and Position
/// (d(-C(x) v)/dx through d_ij, Phi_ij, A_i^-1 and chi_i), Heat w.r.t. Velocity and Position.
/// Positions of @p stencil and @p velocities must be those the blocks are wanted at.
void add_dissipation_jacobian(const DissipationParams& params, HeatingMode heating,
                              const GradientStencil& stencil, const ConstMatrixRef& velocities,
                              const ConstVectorRef& weights, JacobianSink& sink);

/// Adds only the Force-Velocity blocks -C(x) of @p stencil (exact or compact), row by row: row k
/// gathers w_i chi_i [...] from every stencil i it belongs to, in a fixed order. The same blocks as
/// the Force-Velocity part of add_dissipation_jacobian() (summed in another order); the rows are
/// threaded when sink.concurrent_rows(), with the same bits for any thread count.
void add_friction_rows(const DissipationParams& params, const GradientStencil& stencil,
                       const ConstVectorRef& weights, JacobianSink& sink);

/// Scratch of add_dissipation_jacobian(), kept between calls so that refreshing the blocks
/// allocates nothing once it has grown.
struct DissipationJacobianWorkspace {
    std::vector<int> members;           ///< particles of one stencil (itself first)
    std::vector<double> coefficients;   ///< D per member
    std::vector<double> force_blocks;   ///< D*D per (member, member)
    std::vector<double> heat_blocks;    ///< D per (member, member)
    Matrix velocity_derivative;         ///< dD/dv, D x N
};

/// Same, with scratch kept by the caller.
void add_dissipation_jacobian(const DissipationParams& params, HeatingMode heating,
                              const GradientStencil& stencil, const ConstMatrixRef& velocities,
                              const ConstVectorRef& weights, DissipationJacobianWorkspace& work, JacobianSink& sink);

/// Scratch of add_dissipation_product(), kept between calls (allocation-free once grown).
struct DissipationProductWorkspace {
    Matrix entry_change;      ///< D x entries: h_ij, the change of g_ij beyond the A_i^-1 term
    Matrix change_sum;        ///< D x N: sum_j h_ij
    Matrix moment_change;     ///< D*D x N: M_i = A_i^-1 dA_i (d A_i^-1 = -M_i A_i^-1)
    Matrix strain_change;     ///< D*D x N: dS_i
    Vector weight_change;     ///< d(w_i chi_i)
};

/// The directional derivative of the dissipative forces and heating along positions @p dx and
/// velocities @p dv (D x N each), with the weights moving by @p dw (one per particle; zeros when
/// they do not move), added to @p force (D x N) and @p heat (N), without forming any block:
/// the same as applying the blocks of add_dissipation_jacobian() and add_weight_chain_rule()
/// to the direction, at the cost of about two evaluations. @p evaluation comes from
/// evaluate_dissipation() at the same state. Owner computes, threaded; same bits for any
/// thread count.
void add_dissipation_product(const DissipationParams& params, HeatingMode heating, const GradientStencil& stencil,
                             const ConstMatrixRef& velocities, const ConstVectorRef& weights,
                             const DissipationEvaluation& evaluation, const ConstMatrixRef& dx,
                             const ConstMatrixRef& dv, const ConstVectorRef& dw, DissipationProductWorkspace& work,
                             Eigen::Ref<Matrix> force, Eigen::Ref<Vector> heat);

/// Adds the chain-rule terms through weight w_i: d(F^d, q)/d var_m += d(F^d, q)/dw_i dw_i/dvar_m.
/// @p dw_dvar holds dw_i / d var_m (D entries for Position or Velocity, 1 for Temperature);
/// @p evaluation must come from evaluate_dissipation at the same state.
void add_weight_chain_rule(HeatingMode heating, const GradientStencil& stencil,
                           const DissipationEvaluation& evaluation,
                           const ConstMatrixRef& velocities, int i, Block var, int m,
                           const double* dw_dvar, JacobianSink& sink);

}  // namespace mesotherm
