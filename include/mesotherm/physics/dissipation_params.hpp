#pragma once
/// @file dissipation_params.hpp
/// @brief Parameters of the dissipation function (docs/theory.md, Part II section 2), a plain struct.

#include <string>
#include <vector>

#include "mesotherm/enum_names.hpp"

namespace mesotherm {

/// What the dissipation weight w_i ("potential at the particle", eq. 17) is.
enum class DissipationWeight {
    PotentialShare,  ///< w_i = |particle i's share of the potential energy| (default)
    Unit             ///< w_i = V0 for every particle
};

/// Everything that defines D(x, v) = sum_i w_i chi_i [eta |dev S_i|^2 + (zeta/2) (tr S_i)^2].
/// eta and zeta are times (the weight carries the energy scale); radius is in units of r0.
struct DissipationParams {
    double eta = 1.0;                ///< shear time (>= 0)
    double zeta = 1.0;               ///< bulk time (>= 0)
    double radius = 2.0;             ///< support of the least-squares weight Phi, in units of r0
    DissipationWeight weight = DissipationWeight::PotentialShare;  ///< what w_i is
    /// Isotropy rho_i = det A_i / (tr A_i / D)^D of the neighbourhood moment, in [0, 1].
    /// Below isotropy_floor the gradient is not resolved and particle i does not dissipate
    /// (chi_i = 0); above isotropy_full chi_i = 1; in between a C2 quintic step.
    double isotropy_floor = 1e-3;
    double isotropy_full = 1e-2;     ///< see isotropy_floor
    /// Per particle, when particles differ in material: each one's eta and zeta (D_i uses its
    /// own). The model fills them from ModelOptions::materials (any value set here is replaced);
    /// empty: eta and zeta for every particle.
    std::vector<double> particle_eta, particle_zeta;

    /// Throws mesotherm::Error naming the parameter when a value is out of range.
    void validate() const;
};

/// The names of the dissipation weights (case key dissipation.weight); "potential-share" is "potential".
inline constexpr EnumName<DissipationWeight> dissipation_weight_names[] = {
    {DissipationWeight::PotentialShare, "potential"},
    {DissipationWeight::Unit, "unit"},
    {DissipationWeight::PotentialShare, "potential-share", Spelling::Alias}};

/// The value named @p name in dissipation_weight_names; throws mesotherm::Error listing the known names.
DissipationWeight parse_dissipation_weight(const std::string& name);
/// The name of @p weight in dissipation_weight_names.
std::string to_string(DissipationWeight weight);

}  // namespace mesotherm
