#pragma once
/// @file jacobian_sink.hpp
/// @brief How a physics term hands its derivative blocks to whoever assembles a Jacobian.
///
/// Terms differentiate their own physical outputs (a force, a heat rate, dE/dT) with
/// respect to particle variables; the model turns those into rows of d y'/d y (dividing by
/// mass or heat capacity). Terms never see the ODE or SUNDIALS.

#include <vector>

#include "mesotherm/state_layout.hpp"

namespace mesotherm {

/// The physical output a derivative block belongs to.
enum class Output {
    Force,              ///< F_i, D rows
    Heat,               ///< heat rate into particle i (heating or conduction), 1 row
    TemperatureGradient, ///< g_i = dE/dT_i of the potential energy, 1 row
    PositionRate        ///< x'_i (the kinematics), D rows
};

/// Receives blocks d out_i / d var_j. A block has rows(out) x cols(var) entries, column
/// major, where Force and PositionRate have D rows, Heat and TemperatureGradient one; Position and Velocity
/// variables D columns, Temperature one. Calls for the same (out, var, i, j) add up.
class JacobianSink {
public:
    virtual ~JacobianSink() = default;
    /// Adds @p block = d out_i / d var_j (rows(out) x cols(var), column major) to the Jacobian.
    virtual void add(Output out, Block var, int i, int j, const double* block) = 0;
    /// False when blocks d out / d var are dropped anyway: a physics routine may then skip
    /// computing them (a preconditioner needs only the velocity and temperature couplings).
    virtual bool wants(Output /*out*/, Block /*var*/) const { return true; }
    /// True when add() may be called from several threads at once for different rows i (each
    /// block goes to row i only): a physics routine may then assemble its rows in parallel.
    virtual bool concurrent_rows() const { return false; }
    /// Preconditioners only: non-null asks for a compact approximation of the Force-Velocity
    /// coupling, built from the neighbour-list entries marked here (one flag per entry of the
    /// pair geometry), instead of the exact coupling. Terms without one give the exact coupling.
    virtual const std::vector<char>* compact_members() const { return nullptr; }
};

}  // namespace mesotherm
