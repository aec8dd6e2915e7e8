#pragma once
/// @file conduction.hpp
/// @brief Heat conduction Q_i = sum_j kappa Psi(r_ij) (T_j - T_i) and the temperature closures (docs/theory.md, Part II sections 6-7).
///
/// Psi is the compact bump of velocity_gradient.hpp normalised to Psi(r0) = 1, so kappa is the
/// conductance of a bond of the reference length. Every pair exchanges equal and opposite
/// fluxes, so conduction alone conserves sum_i c_i T_i; a particle with no neighbour inside the
/// kernel (a free surface, an isolated particle) exchanges nothing: surfaces are insulated.

#include <vector>

#include "mesotherm/box.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/pair_geometry.hpp"
#include "mesotherm/physics/heat_params.hpp"
#include "mesotherm/physics/jacobian_sink.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// Psi(r) = bump(r) / bump(r0) for support R = radius r0 (C2 at R, 1 at r0).
double conduction_kernel(double r, double support, double r0);

/// Throws mesotherm::Error unless params.particle_conductivity is empty or has @p particles entries.
void require_particle_conductivities(const HeatParams& params, int particles);
/// d Psi / dr.
double conduction_kernel_derivative(double r, double support, double r0);

/// Heat rates of one conduction evaluation.
struct ConductionResult {
    Vector heat;            ///< Q_i, for every particle (held ones included)
    double into_held = 0.0; ///< sum of Q_i over held particles: heat drawn off into held groups
};

/// Evaluates Q_i. @p held (empty, or one flag per particle) marks particles whose temperature
/// the boundary condition holds; their Q_i is still computed and its sum is into_held (flows
/// between two held particles cancel in it). @p neighbors needs cutoff >= params.radius * r0.
ConductionResult conduct(const HeatParams& params, double r0, const Box& box,
                         const ConstMatrixRef& positions, const ConstVectorRef& temperatures,
                         const NeighborList& neighbors, const std::vector<bool>& held = {});

/// The fast path: adds Q_i to @p heat (N) for the pair geometry @p pairs (range at least
/// params.radius * r0) and temperatures @p T. Owner computes, threaded, allocation-free.
void add_conduction(const HeatParams& params, double r0, const PairGeometry& pairs, const double* T, double* heat);

/// Adds the exact blocks Heat w.r.t. Temperature (the conduction Laplacian, dQ_i/dT_j) and
/// Heat w.r.t. Position (through Psi(r_ij)), for every particle; the model drops held rows.
void add_conduction_jacobian(const HeatParams& params, double r0, const Box& box,
                             const ConstMatrixRef& positions, const ConstVectorRef& temperatures,
                             const NeighborList& neighbors, JacobianSink& sink);

/// Capacity seen by dT_i/dt: c_i (paper closure) or c_i + g_i with g_i = dE/dT_i (consistent).
/// Throws mesotherm::Error naming the first particle whose effective capacity is not positive.
Vector effective_capacities(HeatClosure closure, const ConstVectorRef& capacities,
                            const ConstVectorRef& temperature_gradient);

/// dT_i/dt = (q_i + Q_i) / effective capacity_i for @p closure.
Vector temperature_rates(HeatClosure closure, const ConstVectorRef& capacities,
                         const ConstVectorRef& temperature_gradient, const ConstVectorRef& heating,
                         const ConstVectorRef& conduction);

}  // namespace mesotherm
