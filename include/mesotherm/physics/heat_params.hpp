#pragma once
/// @file heat_params.hpp
/// @brief Parameters of heating, heat conduction and the temperature closure (docs/theory.md, Part II sections 4, 6 and 7).

#include <string>

namespace mesotherm {

/// Which particle receives the heat of dissipation.
enum class HeatingMode {
    Local,  ///< q_i = 2 D_i: frame independent, never negative (default)
    Paper   ///< q_i = v_i . dD/dv_i, eq. (20) of the paper: same total, not Galilean invariant
};

/// How the heat rate becomes a temperature rate.
enum class HeatClosure {
    Paper,      ///< c_i dT_i/dt = q_i + Q_i (eq. 20)
    Consistent  ///< (c_i + dE/dT_i) dT_i/dt = q_i + Q_i: conserves H with a T-dependent potential
};

/// Heat capacity, conduction and closure. Lengths in units of r0.
struct HeatParams {
    double capacity = 1.0;       ///< heat capacity c of every particle (> 0)
    double conductivity = 0.0;   ///< kappa: conductance of a bond of length r0 (>= 0)
    double radius = 1.5;         ///< support of the conduction kernel Psi, in units of r0 (> 1)
    HeatingMode heating = HeatingMode::Local;   ///< which particle receives the dissipated heat
    HeatClosure closure = HeatClosure::Paper;   ///< how heat rates become temperature rates

    /// Throws mesotherm::Error naming the parameter when a value is out of range.
    void validate() const;
};

/// Parses "local" and "paper"; throws mesotherm::Error otherwise.
HeatingMode parse_heating_mode(const std::string& name);
/// Parses "paper" and "consistent"; throws mesotherm::Error otherwise.
HeatClosure parse_heat_closure(const std::string& name);
/// The case-file name of @p mode.
std::string to_string(HeatingMode mode);
/// The case-file name of @p closure.
std::string to_string(HeatClosure closure);

}  // namespace mesotherm
