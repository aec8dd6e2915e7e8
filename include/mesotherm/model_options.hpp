#pragma once
/// @file model_options.hpp
/// @brief The physics of a run as plain structs: potential, dissipation, heat, group conditions.

#include <array>
#include <string>
#include <vector>

#include "mesotherm/enum_names.hpp"
#include "mesotherm/physics/dissipation_params.hpp"
#include "mesotherm/physics/heat_params.hpp"
#include "mesotherm/physics/material.hpp"
#include "mesotherm/physics/potential_params.hpp"
#include "mesotherm/physics/wall_params.hpp"
#include "mesotherm/time_function.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// What a named group of particles is held at or pushed with.
///
/// A held velocity makes the group prescribed on the axes in @p hold_axes (all, by default):
/// those velocity components follow the prescribed value (their rates are its time derivative,
/// their positions move with it), whatever forces act on them; the other components move
/// freely under the forces, the group's force included. A held temperature makes the group a
/// heat reservoir (heater or cooler). An external force acts on every free component of the
/// group's particles (on prescribed components it is taken up by the holder). Each prescribed
/// value is constant, or follows its schedule (piecewise-linear in t) when that is not empty.
///
/// A rigid group moves as one body (translation only) on its rigid axes (rigid_axes, less the
/// axes hold_axes holds): every member's velocity component there has the rate
/// (sum over members of F_axis) / (sum of member masses), F including the group's force. Members
/// start at the group's mass-weighted mean velocity on those axes (Model::initial_state).
struct GroupCondition {
    std::string group;                   ///< name of a System group
    bool hold_velocity = false;          ///< true: the group's velocities are prescribed (on hold_axes)
    Vec3 velocity = Vec3::Zero();        ///< the prescribed velocity (used when hold_velocity); 0 on free axes
    /// The axes whose velocity component hold_velocity prescribes (x, y, z); the others are free.
    std::array<bool, 3> hold_axes{{true, true, true}};
    VectorTimeFunction velocity_schedule;  ///< non-empty: the prescribed velocity as a function of t
    bool hold_temperature = false;       ///< true: the group is a heat reservoir
    double temperature = 0.0;            ///< the reservoir temperature (>= 0, used when hold_temperature)
    TimeFunction temperature_schedule;   ///< non-empty: the reservoir temperature as a function of t
    Vec3 force = Vec3::Zero();           ///< external force per particle
    VectorTimeFunction force_schedule;   ///< non-empty: the force per particle as a function of t
    bool rigid = false;                  ///< true: the group moves as one body on its rigid axes
    /// The axes on which a rigid group moves as one (x, y, z); an axis hold_axes holds is held instead.
    std::array<bool, 3> rigid_axes{{true, true, true}};

    /// True when the group moves as one body along @p axis (rigid there and not held there).
    bool rigid_on(int axis) const {
        const std::size_t a = std::size_t(axis);
        return rigid && rigid_axes[a] && !(hold_velocity && hold_axes[a]);
    }

    /// The prescribed velocity at @p t (velocity, or its schedule's value).
    Vec3 velocity_at(double t) const { return velocity_schedule.empty() ? velocity : velocity_schedule.value(t); }
    /// d/dt of the prescribed velocity at @p t.
    Vec3 velocity_rate_at(double t) const {
        return velocity_schedule.empty() ? Vec3::Zero() : Vec3(velocity_schedule.rate(t));
    }
    /// The reservoir temperature at @p t.
    double temperature_at(double t) const {
        return temperature_schedule.empty() ? temperature : temperature_schedule.value(t);
    }
    /// d/dt of the reservoir temperature at @p t.
    double temperature_rate_at(double t) const {
        return temperature_schedule.empty() ? 0.0 : temperature_schedule.rate(t);
    }
    /// The force per particle at @p t.
    Vec3 force_at(double t) const { return force_schedule.empty() ? force : force_schedule.value(t); }
    /// True when the group applies a force at some time.
    bool has_force() const {
        if (force_schedule.empty()) return !force.isZero(0.0);
        for (const Vec3& f : force_schedule.values)
            if (!f.isZero(0.0)) return true;
        return false;
    }
};

/// How the block preconditioner (GMRES) solves its velocity and temperature blocks.
enum class BlockSolver {
    Automatic,  ///< SparseLu up to largest_sparse_lu_preconditioner(D) particles, Amg above
    SparseLu,   ///< exact sparse LU (Eigen): few Krylov iterations, cost and memory superlinear in N
    Amg         ///< three BoomerAMG V-cycles (hypre): approximate, cost linear in N; needs MPI (see docs/library.md)
};

/// What the preconditioner's velocity block I - gamma J_vv holds (J_vv = -M^-1 C, C = B^T H B: B the
/// least-squares strain-rate operator of each particle's stencil, H its viscosity).
enum class VelocityBlock {
    /// The compact operator reduced to one scalar matrix shared by the D velocity components: each
    /// D x D coupling replaced by its mean diagonal (trace / D) times the identity. A D^2-th of the
    /// compact block's memory and D solves of a scalar matrix per application; spectrally about as
    /// close to the exact block as the compact one (docs/theory.md, "Preconditioner (GMRES)").
    Scalar,
    /// The same operator as the exact block, built from each particle's nearest stencil members
    /// only (closer than compact_block_radius): the pattern of the particles sharing such a
    /// stencil instead of two stencil hops, a fraction of the memory and of each V-cycle.
    Compact,
    /// The exact block on the two-hop pattern.
    Exact
};

/// The names of the velocity blocks (case key integrator.velocity_block).
inline constexpr EnumName<VelocityBlock> velocity_block_names[] = {
    {VelocityBlock::Scalar, "scalar"}, {VelocityBlock::Compact, "compact"}, {VelocityBlock::Exact, "exact"}};
/// The name of @p block in velocity_block_names.
std::string to_string(VelocityBlock block);
/// Inverse of to_string(VelocityBlock); throws mesotherm::Error listing the known names.
VelocityBlock parse_velocity_block(const std::string& name);

/// Particles up to which BlockSolver::Automatic picks SparseLu in @p dim dimensions: 1500 in 2D, 500
/// in 3D (measured with the scalar velocity block, docs/performance.md).
constexpr int largest_sparse_lu_preconditioner(int dim) { return dim == 2 ? 1500 : 500; }

/// The names of the block solvers (case key integrator.preconditioner).
inline constexpr EnumName<BlockSolver> block_solver_names[] = {
    {BlockSolver::Automatic, "auto"}, {BlockSolver::SparseLu, "lu"}, {BlockSolver::Amg, "amg"}};
/// The name of @p solver in block_solver_names.
std::string to_string(BlockSolver solver);
/// Inverse of to_string(BlockSolver); throws mesotherm::Error listing the known names.
BlockSolver parse_block_solver(const std::string& name);

/// Everything the model needs besides the System itself.
struct ModelOptions {
    PotentialParams potential;           ///< the conservative energy E(x, T)
    bool dissipation_enabled = false;    ///< off: no dissipative force and no heating
    DissipationParams dissipation;       ///< the dissipation function (used when dissipation_enabled)
    HeatParams heat;                     ///< heat.conductivity = 0 switches conduction off
    std::vector<GroupCondition> conditions;  ///< held velocities, reservoirs and external forces, per group
    /// A body force per unit mass (gravity-like): F_i = m_i g on every free velocity component.
    Vec3 gravity = Vec3::Zero();
    /// Smooth walls: planes with a wall potential acting on every particle near them.
    std::vector<WallParams> walls;
    /// Materials of groups' particles (docs/materials.md); a particle in none has the default
    /// material: potential.Tm and width, dissipation.eta and zeta, heat.capacity and conductivity.
    /// A particle may be in one material group at most. Empty: one material, at no extra cost.
    std::vector<MaterialAssignment> materials;
    double skin = 0.3;                   ///< Verlet skin of the neighbour list, in units of r0
    /// IMEX split: true puts the kinematics x' = v into the implicit part with the dissipation
    /// (the fast damped [x, v] subsystem is then solved implicitly as a whole); false keeps it
    /// explicit with the conservative forces. See docs/theory.md, "IMEX split".
    bool implicit_kinematics = true;
    /// How the GMRES block preconditioner solves its blocks (costs, not results).
    BlockSolver block_solver = BlockSolver::Automatic;
    /// BoomerAMG V-cycles per block solve (BlockSolver::Amg; measured, docs/performance.md).
    int amg_cycles = 2;
    /// What the preconditioner's velocity block holds (costs, not results).
    VelocityBlock velocity_block = VelocityBlock::Scalar;
    /// Scalar and Compact blocks: stencil members closer than this (units of r0) enter the block.
    double compact_block_radius = 1.5;
    /// MPI runs: particles are cut afresh among the processes (and migrate) once the ghosts over
    /// all processes exceed this factor times their count just after the last cut (flowing
    /// matter spreads each domain); 0: never (costs, not results; docs/scaling.md).
    double rebalance_ghost_growth = 2.0;

    /// Throws mesotherm::Error naming the parameter when a value is out of range.
    void validate() const;
    /// The material of particles in no material group (from potential, dissipation and heat).
    Material default_material() const;
    /// True when some particle dissipates: dissipation on and eta or zeta > 0 in some material.
    bool dissipates() const;
    /// True when some bond conducts heat: conductivity > 0 in some material.
    bool conducts() const;
    /// The times at which the right-hand side jumps in t, sorted and unique: the knots of the
    /// held velocity and temperature schedules (their rates are piecewise constant). A force
    /// schedule is continuous in t, so its knots are not among them.
    std::vector<double> rate_jumps() const;
};

}  // namespace mesotherm
