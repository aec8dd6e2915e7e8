#pragma once
/// @file observables.hpp
/// @brief What users measure, written with every frame (docs/output.md, "Observables"): for
///        every group the force it feels, the work that force does and the heat that flows
///        into it (both integrated over the accepted steps like the energy flows), its mean
///        temperature and velocity and its particle count; the net mass through a plane; the
///        molten fraction of a region.

#include <map>
#include <string>
#include <vector>

#include "mesotherm/enum_names.hpp"
#include "mesotherm/physics/potential_params.hpp"
#include "mesotherm/system.hpp"

namespace mesotherm {

class ParticleModel;
struct ParticleLoads;

/// What an entry of `run.observables` measures.
enum class ObservableKind {
    MassFlux,        ///< net mass through the plane x_axis = at, +axis direction counted positive
    MoltenFraction,  ///< fraction of the particles in a region whose pair weight alpha(T) < 1/2
};

inline constexpr EnumName<ObservableKind> observable_kind_names[] = {
    {ObservableKind::MassFlux, "mass_flux"}, {ObservableKind::MoltenFraction, "molten_fraction"}};

/// One entry of a case's `run.observables`.
struct ObservableSpec {
    std::string name;                              ///< H5MD name: /observables/<name>
    ObservableKind kind = ObservableKind::MassFlux;
    int axis = 0;                                  ///< mass_flux: the plane's normal axis (0, 1, 2)
    double at = 0.0;                               ///< mass_flux: the plane's coordinate on that axis
    Region region;                                 ///< molten_fraction: positions folded into the box
};

/// The observables every run writes (energies and boundary flows): no entry of `run.observables` takes these names.
inline constexpr const char* reserved_observable_names[] = {
    "kinetic_energy",  "potential_energy", "thermal_energy",  "total_energy",
    "dissipated_energy", "reservoir_heat", "prescribed_work", "external_work"};

/// The per-group quantities written for every group, as `<group>.<quantity>`; vectors get
/// one entry per axis (`<group>.force_x`, ...).
inline constexpr const char* group_observable_quantities[] = {"count", "force", "work", "heat",
                                                              "mean_temperature", "mean_velocity"};

/// The observables of one run on the processes of a model: each process adds up what it owns,
/// the sums are taken over the processes, so every process holds the same values.
///
/// Group work and heat are integrals over the accepted steps (trapezoidal rule, as
/// EnergyFlows): work = integral of sum_{i in g} F_i . v_i, heat = integral of sum_{i in g}
/// P_i, with F_i the total force on i from the rest of the system and P_i the heat flowing
/// into it (its heating_power). For a held-velocity group F is the load on the holder (the
/// holder's reaction is -F); for a held-temperature group -heat is what the reservoir gave.
/// The mass flux counts, for every particle, how many times its unwrapped position crossed
/// the plane (on a periodic axis: the plane and its periodic images) since the start.
class RunObservables {
public:
    /// For the groups of @p model's system and @p specs (validated: names unique, not a group's
    /// or a reserved one, without '.' or '/'; axes inside the dimension). Throws mesotherm::Error naming the problem.
    RunObservables(const ParticleModel& model, std::vector<ObservableSpec> specs);

    /// Starts the integrals (at zero) and the crossing counts at the state (t, y). Collective.
    void start(ParticleModel& model, double t, const double* y);
    /// Adds the step that ended at @p t to the integrals, from the model's loads at the state
    /// its energy flows were accounted at (ParticleModel::accepted_loads): call after every
    /// accepted step. Collective.
    void step_accepted(ParticleModel& model, double t);
    /// Continues the cumulative observables of an earlier run (its totals by name, as
    /// cumulative() gave them; a missing name continues from 0): call after start().
    void continue_from(const std::map<std::string, double>& totals);
    /// The observables that accumulate over a run (the groups' work and heat, the mass fluxes:
    /// a checkpoint keeps them so that a restart continues them) at the state @p y of the last
    /// accepted step, without evaluating the model (the fluxes need the positions alone). Collective.
    std::map<std::string, double> cumulative(const ParticleModel& model, const double* y) const;
    /// Every observable at (t, y), by name (the same on every process). Collective.
    std::map<std::string, double> values(ParticleModel& model, double t, const double* y) const;

private:
    /// Per group: D force components, power F.v, heating power of @p loads; summed over processes.
    std::vector<double> group_rates(ParticleModel& model, const ParticleLoads& loads) const;
    /// Per mass-flux observable and particle id: the plane images below the particle at @p y.
    std::vector<double> plane_sides(const ParticleModel& model, const double* y) const;
    /// Per mass-flux observable: the net mass through its plane at @p y since the run started,
    /// plus what earlier runs carried (summed over processes). Collective.
    std::vector<double> mass_fluxes(const ParticleModel& model, const double* y) const;

    int dim_ = 0;
    std::vector<std::string> group_names_;
    std::vector<std::vector<char>> in_group_;   // [group][particle id]
    std::vector<ObservableSpec> specs_;
    PotentialParams phase_;                     // alpha(T) of each particle id, for molten fractions
    std::vector<double> rates_;                 // group_rates at the last accepted step
    std::vector<double> work_, heat_;           // per group
    std::vector<double> sides_at_start_;        // [flux observable][particle id]
    std::map<std::string, double> carried_flux_;  // mass fluxes of earlier runs, by name
    double last_time_ = 0.0;
};

}  // namespace mesotherm
