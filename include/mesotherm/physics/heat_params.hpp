#pragma once
/// @file heat_params.hpp
/// @brief Parameters of heating, heat conduction and the temperature closure (docs/theory.md, Part II sections 4, 6 and 7).

#include <string>
#include <vector>

#include "mesotherm/enum_names.hpp"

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
    /// Per particle, when particles differ in material: each one's conductivity; a bond conducts
    /// at bond_conductivity() of its two (physics/material.hpp). The model fills it from
    /// ModelOptions::materials (any value set here is replaced); empty: conductivity for every bond.
    std::vector<double> particle_conductivity;

    /// The conductivity of the bond between particles @p i and @p j.
    double bond_conductivity_of(int i, int j) const;

    /// Throws mesotherm::Error naming the parameter when a value is out of range.
    void validate() const;
};

/// The names of the heating modes (case key heat.heating).
inline constexpr EnumName<HeatingMode> heating_mode_names[] = {{HeatingMode::Local, "local"},
                                                               {HeatingMode::Paper, "paper"}};
/// The names of the temperature closures (case key heat.closure).
inline constexpr EnumName<HeatClosure> heat_closure_names[] = {{HeatClosure::Paper, "paper"},
                                                               {HeatClosure::Consistent, "consistent"}};

/// The value named @p name in heating_mode_names; throws mesotherm::Error listing the known names.
HeatingMode parse_heating_mode(const std::string& name);
/// The value named @p name in heat_closure_names; throws mesotherm::Error listing the known names.
HeatClosure parse_heat_closure(const std::string& name);
/// The name of @p mode in heating_mode_names.
std::string to_string(HeatingMode mode);
/// The name of @p closure in heat_closure_names.
std::string to_string(HeatClosure closure);

}  // namespace mesotherm
