#pragma once
/// @file velocity_gradient.hpp
/// @brief Per-particle velocity gradient L_i = B_i A_i^-1 by weighted least squares (docs/theory.md, Part II section 1).
///
/// With d_ij = x_j - x_i (minimum image), u_ij = v_j - v_i and Phi_ij = Phi(r_ij), L_i minimises
/// sum_j Phi_ij |u_ij - L d_ij|^2, so L_i = B_i A_i^-1 with A_i = sum_j Phi_ij d_ij d_ij^T and
/// B_i = sum_j Phi_ij u_ij d_ij^T. L_i is linear in v: L_i = sum_j u_ij g_ij^T with
/// g_ij = Phi_ij A_i^-1 d_ij. Everything that depends on positions only lives in a GradientStencil,
/// built once per position and reused for any number of velocity fields.

#include <cstdint>
#include <vector>

#include "mesotherm/box.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/pair_geometry.hpp"
#include "mesotherm/physics/dissipation_params.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// Compact bump (1 - (r/R)^2)^3 for r < R, 0 beyond: value 1 at r = 0, C2 at its support R.
double compact_bump(double r, double support);
/// d compact_bump / dr.
double compact_bump_derivative(double r, double support);
// Defined here so per-bond loops inline them.
inline double compact_bump(double r, double support) {
    if (r >= support) return 0.0;
    const double s = 1.0 - (r / support) * (r / support);
    return s * s * s;
}

inline double compact_bump_derivative(double r, double support) {
    if (r >= support) return 0.0;
    const double q = r / support;
    const double s = 1.0 - q * q;
    return -6.0 * q * s * s / support;
}

/// The C2 quintic step 6t^5 - 15t^4 + 10t^3 on [0, 1], clamped to 0 and 1 outside.
double smooth_step(double t);
/// d smooth_step / dt.
double smooth_step_derivative(double t);

/// The position-only part of the least-squares gradient around every particle.
///
/// Particle i's neighbours (r_ij < support) are entries offsets[i] .. offsets[i+1] of the
/// per-entry arrays (which may be longer than offsets[N]: they keep some room, so that refilling
/// them rarely allocates). chi_i is the confidence of the fit: 0 when A_i is singular or too
/// anisotropic to resolve a D-dimensional gradient (isolated particle, collinear or coplanar
/// neighbours), 1 when well conditioned. Where chi_i = 0, A_i^-1, g_ij and L_i are stored as 0.
struct GradientStencil {
    int dim = 2;                         ///< D
    int particles = 0;                   ///< N
    double support = 2.0;                ///< absolute support radius of Phi
    std::vector<std::int64_t> offsets;   ///< N + 1 entry offsets
    std::vector<int> neighbors;          ///< j of each entry
    std::vector<std::int64_t> reverse;   ///< the entry (j, i) of j for entry (i, j) of i
    std::vector<std::int64_t> list_entry;    ///< the full neighbour-list entry of each entry
    std::vector<std::int64_t> stencil_entry; ///< per full-list entry: its stencil entry, or -1
    Matrix displacement;                 ///< D x entries: d_ij = x_j - x_i
    Vector weight;                       ///< Phi(r_ij) per entry
    Vector weight_slope;                 ///< Phi'(r_ij) per entry
    Matrix coefficient;                  ///< D x entries: g_ij = Phi_ij A_i^-1 d_ij
    Matrix coefficient_sum;              ///< D x N: G_i = sum_j g_ij
    Matrix inverse_moment;               ///< D*D x N: A_i^-1, column-major per particle
    Vector moment_trace;                 ///< tr A_i
    Vector isotropy;                     ///< rho_i = det A_i / (tr A_i / D)^D in [0, 1]
    Vector confidence;                   ///< chi_i = smooth_step((rho_i - floor) / (full - floor))
    Vector confidence_slope;             ///< d chi_i / d rho_i

    /// Number of neighbours of particle @p i.
    int count(int i) const { return static_cast<int>(offsets[i + 1] - offsets[i]); }
};

/// Builds the stencil for @p positions (D x N). The weight support is params.radius * r0;
/// @p neighbors must be built for these particles with a cutoff of at least that support.
GradientStencil build_gradient_stencil(const Box& box, const ConstMatrixRef& positions,
                                       const NeighborList& neighbors,
                                       const DissipationParams& params, double r0);

/// Refills @p stencil for the pair geometry @p pairs (range at least params.radius * r0):
/// the fast path, allocation-free once @p stencil has the list's size. Threaded.
void fill_gradient_stencil(const PairGeometry& pairs, const DissipationParams& params, double r0,
                           GradientStencil& stencil);

/// Same, with only the entries of @p pairs flagged in @p members (one flag per entry, symmetric:
/// (j, i) flagged with (i, j)) as stencil members: the compact stencil of a preconditioner. Its
/// per-entry arrays are sized to the members, not to the full list.
void fill_gradient_stencil(const PairGeometry& pairs, const DissipationParams& params, double r0,
                           const std::vector<char>& members, GradientStencil& stencil);

/// L_i of every particle as a D*D x N array (L_i(a, b) at row a + D b); zero where chi_i = 0.
Matrix velocity_gradients(const GradientStencil& stencil, const ConstMatrixRef& velocities);

/// The strain rates S_i = (L_i + L_i^T) / 2, same layout as velocity_gradients().
Matrix strain_rates(const Matrix& gradients, int dim);

}  // namespace mesotherm
