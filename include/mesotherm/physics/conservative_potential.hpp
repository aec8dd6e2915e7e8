#pragma once
/// @file conservative_potential.hpp
/// @brief The mixed potential E(x, T) of docs/theory.md, Part I sections 1-3 (corrected eq. 12):
/// E = sum_i [ alpha(T_i) (1/2) sum_j phi_ij + beta(T_i) V*(n_i) ], beta = 1 - alpha.

#include <vector>

#include "mesotherm/box.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/pair_geometry.hpp"
#include "mesotherm/physics/density_kernel.hpp"
#include "mesotherm/physics/jacobian_sink.hpp"
#include "mesotherm/physics/many_body.hpp"
#include "mesotherm/physics/mixing.hpp"
#include "mesotherm/physics/pair_potential.hpp"
#include "mesotherm/physics/potential_params.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// Everything one evaluation of the potential produces.
struct PotentialEvaluation {
    double energy = 0.0;                  ///< E
    double energy_pair = 0.0;             ///< sum_i alpha_i (1/2) sum_j phi_ij
    double energy_many = 0.0;             ///< sum_i beta_i V*(n_i)
    double energy_pair_unweighted = 0.0;  ///< sum over bonds of phi_ij (alpha = 1)
    double energy_many_unweighted = 0.0;  ///< sum_i V*(n_i) (beta = 1)
    Matrix forces;                        ///< D x N, F = -dE/dx
    Vector energy_gradient_T;             ///< N, g_i = dE/dT_i
    Vector particle_energy;               ///< N, e_i = alpha_i (1/2) sum_j phi_ij + beta_i V*(n_i); sums to E
    Vector density;                       ///< N, n_i
};

/// Per-particle quantities of one evaluation, kept between calls: an evaluation allocates
/// nothing once the workspace has the particle count.
struct ConservativeWorkspace {
    std::vector<TemperatureFactor> alpha;   ///< alpha(T_i)
    std::vector<TemperatureFactor> scale;   ///< s(T_i)
    std::vector<EmbeddingValue> embed;      ///< V*(n_i) and its derivatives
    std::vector<double> embed_slope;        ///< beta_i V*'(n_i)
    std::vector<double> density;            ///< n_i
    std::vector<double> pair_share;         ///< (1/2) sum_j phi_ij (unweighted)
    std::vector<double> particle_energy;    ///< e_i = alpha_i pair_share_i + beta_i V*(n_i)

    /// Sizes every array for @p particles (no allocation when already that size).
    void resize(int particles);
    /// E = sum_i e_i, summed in particle order.
    double energy() const;
    /// Sum of particle_energy over particles [0, @p first) (the owned ones of a distributed model).
    double energy(int first) const;
};

/// Scratch of the derivative passes, kept between calls.
struct ConservativeJacobianWorkspace {
    std::vector<double> tt_diagonal;     ///< d2E/dT_i^2
    std::vector<int> hop_particle;       ///< particles that move one n_k (two-hop term)
    std::vector<double> hop_gradient;    ///< d n_k / d x_m for those, D per particle
    std::vector<double> density_change;  ///< beta_i V*''(n_i) dn_i of the direction
};

/// The conservative potential: pair part, many-body part and their temperature-dependent mix.
class ConservativePotential {
public:
    /// Validates @p params; @p dim is 2 or 3 (it fixes the reference lattice, Z and n0).
    ConservativePotential(const PotentialParams& params, int dim);

    /// The largest interaction range, max(pair cutoff, kernel support): build the NeighborList with it.
    double cutoff() const;
    /// Dimension D the potential was built for.
    int dim() const { return dim_; }
    /// The validated parameters.
    const PotentialParams& params() const { return params_; }
    /// The switched radial pair potential.
    const PairPotential& pair() const { return pair_; }
    /// The density kernel K(r), normalised on the reference lattice.
    const DensityKernel& kernel() const { return kernel_; }
    /// The many-body energy V*(n).
    const ManyBodyEnergy& many_body() const { return many_; }

    /// Energy, forces, dE/dT, per-particle energies and densities of positions @p x (D x N)
    /// and temperatures @p T (N). @p neighbors must hold every pair within cutoff() (the list
    /// may hold more; pairs beyond the cutoffs are skipped). Minimum image through @p box.
    void evaluate(const Box& box, const NeighborList& neighbors, const ConstMatrixRef& x,
                  const ConstVectorRef& T, PotentialEvaluation& out) const;
    /// The fast path: per-particle values into @p work, forces added to @p force (D x N,
    /// column-major) and dE/dT_i added to @p temperature_gradient (N), for the pair geometry
    /// @p pairs (range at least cutoff()) and temperatures @p T (N). Owner computes, threaded.
    void evaluate(const PairGeometry& pairs, const double* T, ConservativeWorkspace& work, double* force,
                  double* temperature_gradient) const;
    /// Same, returning a fresh result.
    PotentialEvaluation evaluate(const Box& box, const NeighborList& neighbors, const ConstMatrixRef& x,
                                 const ConstVectorRef& T) const;

    /// Adds the exact derivative blocks to @p sink: Force w.r.t. Position (minus the Hessian,
    /// with the many-body two-hop terms through n_k) and Temperature; TemperatureGradient
    /// (dE/dT_i) w.r.t. Position and Temperature. Blocks are added per pair and per
    /// two-hop pair, so the same (out, var, i, j) may be reported several times.
    void add_jacobian(const Box& box, const NeighborList& neighbors, const ConstMatrixRef& x,
                      const ConstVectorRef& T, JacobianSink& sink) const;

    /// Fast path of add_jacobian(): blocks from the pair geometry and an evaluation at the same
    /// state (@p work from evaluate()); allocation-free once @p scratch has grown.
    void add_jacobian(const PairGeometry& pairs, const ConservativeWorkspace& work,
                      ConservativeJacobianWorkspace& scratch, JacobianSink& sink) const;
    /// Fast path of apply_jacobian(): adds dF (D x N) and dg (N) along (dx, dT) for an evaluation
    /// at the same state. Owner computes, threaded, allocation-free once @p scratch has grown.
    void apply_jacobian(const PairGeometry& pairs, const ConservativeWorkspace& work,
                        ConservativeJacobianWorkspace& scratch, const double* dx, const double* dT, double* dF,
                        double* dg) const;

    /// The Jacobian applied to a direction (@p dx, D x N; @p dT, N) without assembling it:
    /// @p dF = dF/dx dx + dF/dT dT (D x N) and @p dg = d(dE/dT)/dx dx + d(dE/dT)/dT dT (N).
    /// Two passes over the pairs (the two-hop terms go through the density changes).
    void apply_jacobian(const Box& box, const NeighborList& neighbors, const ConstMatrixRef& x,
                        const ConstVectorRef& T, const ConstMatrixRef& dx, const ConstVectorRef& dT, Matrix& dF,
                        Vector& dg) const;

private:
    PotentialParams params_;
    int dim_;
    PairPotential pair_;
    DensityKernel kernel_;
    ManyBodyEnergy many_;
};

}  // namespace mesotherm
