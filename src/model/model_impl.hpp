#pragma once
// Internal state of mesotherm::Model, shared by its translation units.

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <vector>

#include "mesotherm/model.hpp"
#include "mesotherm/neighbors.hpp"
#include "mesotherm/physics/conduction.hpp"
#include "mesotherm/physics/conservative_potential.hpp"
#include "mesotherm/physics/dissipation.hpp"
#include "mesotherm/physics/velocity_gradient.hpp"

namespace mesotherm {

/// Every physics quantity at one state, computed once and shared by rhs, Jacobian and flows.
struct TermValues {
    PotentialEvaluation potential;
    Vector weights;                 ///< dissipation weights w_i
    GradientStencil stencil;
    DissipationEvaluation dissipation;
    Vector conduction;              ///< Q_i
    Vector capacity;                ///< effective capacities
    Vector heat_power;              ///< P_i = q_i + Q_i
    bool has_implicit = false;      ///< dissipation/heat fields are filled
};

/// Rates of the boundary flows at one state (see EnergyFlows).
struct FlowRates {
    double dissipated = 0.0, reservoir = 0.0, prescribed = 0.0, external = 0.0, closure = 0.0;
};

using SparseColumnMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, std::int64_t>;

struct Model::Impl {
    Impl(const System& system, const ModelOptions& options);

    System system;
    ModelOptions options;
    StateLayout layout;
    ConservativePotential potential;
    NeighborList neighbors;
    bool dissipation_on = false;
    bool conduction_on = false;

    std::vector<bool> held_velocity;      // per particle
    std::vector<bool> held_temperature;   // per particle
    Matrix held_velocity_value;           // D x N
    Vector held_temperature_value;        // N
    Matrix external_force;                // D x N (zero on held-velocity particles)
    Vector capacity;                      // c_i

    TermValues terms;

    CsrMatrix pattern;
    std::int64_t pattern_built_at = -1;   // neighbour build count the pattern belongs to
    CsrMatrix cached_jacobian;
    std::vector<double> cached_state;
    double cached_time = 0.0;
    RhsPart cached_part = RhsPart::Full;
    bool cache_valid = false;

    Eigen::SparseLU<SparseColumnMatrix> velocity_solver;
    Eigen::SparseLU<SparseColumnMatrix> temperature_solver;
    double preconditioner_gamma = 0.0;

    EnergyFlows flows;
    FlowRates last_rates;
    double last_flow_time = 0.0;

    /// Updates the neighbour list for positions @p x (rebuilding when needed).
    void refresh_neighbors(const ConstMatrixRef& x);
    /// Fills terms at state y; the implicit fields only when @p implicit.
    void evaluate(const double* y, bool implicit);
    /// Boundary flow rates at state y (evaluates the terms).
    FlowRates flow_rates(const double* y);
    /// Builds the two-hop Jacobian pattern for the current neighbour list.
    void rebuild_pattern();
    /// The Jacobian of f_part at (t, y) into the cache (reused when the same point is asked again).
    const CsrMatrix& assemble(double t, const double* y, RhsPart part);
};

}  // namespace mesotherm
