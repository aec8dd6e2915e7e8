// `mesotherm probe CASE.toml`: spacing, energies and affine moduli of the case's potential
// on its perfect reference lattice, and the material constants the continuum laws need
// (surface energy, melting temperature and range, latent heat, heat conduction, viscosities), as a table
// or as one JSON object.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "command.hpp"
#include "mesotherm/lattice.hpp"
#include "mesotherm/probe.hpp"

namespace mesotherm::cli {
namespace {

struct ProbeOptions {
    std::string case_path;
    double temperature = 0.0;  ///< used when temperature_given
    bool temperature_given = false;
    bool json = false;
    std::vector<std::string> overrides;
};

// Shortest text that reads back to the same double; JSON has no inf or nan.
std::string json_number(double value) {
    return std::isfinite(value) ? fmt::format("{}", value) : std::string("null");
}

/// The case's material constants: viscosities at the probed temperature, the rest independent of it.
struct MaterialConstants {
    SurfaceEnergy surface;
    SurfaceEnergy liquid_surface;  ///< the liquid branch's (many-body energy alone)
    SurfaceEnergy surface_at_temperature;  ///< the mixed model's at the probed temperature
    MeltingProperties melting;
    ThermalProperties thermal;
    double mass = 1.0;  ///< mean particle mass of the case's initial state
    ViscosityProperties viscosity;  ///< at the probed temperature; zero without [dissipation]
};

MaterialConstants material_constants(const Case& probed, const System& system, double temperature) {
    MaterialConstants m;
    const int dim = probed.system.dimension;
    m.surface = probe_surface_energy(probed.potential, dim);
    m.liquid_surface = probe_liquid_surface_energy(probed.potential, dim);
    m.surface_at_temperature = probe_surface_energy_at(probed.potential, dim, temperature);
    m.melting = probe_melting(probed.potential, dim);
    const double spacing = m.melting.melts ? m.melting.spacing : probe_potential(probed.potential, dim, 0.0).spacing;
    m.thermal = probe_thermal(probed.model.heat, probed.potential.r0, dim,
                              std::isfinite(spacing) ? spacing : probed.potential.r0);
    m.mass = system.size() > 0 ? system.masses().mean() : probed.system.mass;
    if (probed.model.dissipation_enabled)
        m.viscosity = probe_viscosity(probed.potential, probed.model.dissipation, dim, temperature, m.mass);
    return m;
}

std::string format_json(const ProbeResult& result, const MaterialConstants& m) {
    const std::vector<std::pair<const char*, double>> fields = {
        {"temperature", result.temperature}, {"spacing", result.spacing},
        {"energy_pair", result.energy_pair}, {"energy_many", result.energy_many},
        {"kernel_exponent", result.kernel_exponent},
        {"bulk_pair", result.bulk_pair},     {"bulk_many", result.bulk_many},
        {"bulk_mix", result.bulk_mix},       {"shear_pair", result.shear_pair},
        {"shear_many", result.shear_many},   {"shear_mix", result.shear_mix},
        {"surface_energy", m.surface.energy}, {"surface_energy_unrelaxed", m.surface.unrelaxed},
        {"liquid_surface_energy", m.liquid_surface.energy},
        {"liquid_surface_energy_unrelaxed", m.liquid_surface.unrelaxed},
        {"surface_energy_at_temperature", m.surface_at_temperature.energy},
        {"melting_temperature", m.melting.temperature}, {"solidus", m.melting.solidus},
        {"liquidus", m.melting.liquidus},    {"latent_heat", m.melting.latent_heat},
        {"latent_heat_per_mass", m.melting.latent_heat / m.mass},
        {"heat_capacity_per_volume", m.thermal.capacity_per_volume},
        {"conductivity", m.thermal.conductivity}, {"thermal_diffusivity", m.thermal.diffusivity},
        {"dissipation_weight", m.viscosity.weight}, {"shear_viscosity", m.viscosity.shear},
        {"bulk_viscosity", m.viscosity.bulk},     {"kinematic_viscosity", m.viscosity.kinematic},
    };
    std::string text = "{";
    for (std::size_t i = 0; i < fields.size(); ++i)
        text += fmt::format("{}\"{}\": {}", i == 0 ? "" : ", ", fields[i].first,
                            json_number(fields[i].second));
    return text + fmt::format(", \"surface_plane\": \"{}\"}}\n", m.surface.plane);
}

std::string format_table(const Case& probed, const ProbeResult& result, const MaterialConstants& m) {
    const int dim = probed.system.dimension;
    std::string text = fmt::format("mesotherm probe: {}\n", probed.name);
    text += fmt::format("  reference lattice {} ({}D, periodic, perfect), T = {}\n",
                        to_string(reference_lattice(dim)), dim, result.temperature);
    text += fmt::format("  {:<28}{:>16.10g}\n", "zero-pressure spacing", result.spacing);
    text += fmt::format("  {:<28}{:>16.10g}\n", "kernel exponent p", result.kernel_exponent);
    text += fmt::format("\n  {:<28}{:>16}{:>16}{:>16}\n", "per particle", "pair", "many-body", "mixed");
    text += fmt::format("  {:<28}{:>16.10g}{:>16.10g}{:>16}\n", "energy (at that spacing)",
                        result.energy_pair, result.energy_many, "");
    text += fmt::format("  {:<28}{:>16.10g}{:>16.10g}{:>16.10g}\n", "bulk modulus (at r0)",
                        result.bulk_pair, result.bulk_many, result.bulk_mix);
    text += fmt::format("  {:<28}{:>16.10g}{:>16.10g}{:>16.10g}\n", "shear modulus (at r0)",
                        result.shear_pair, result.shear_many, result.shear_mix);
    text += fmt::format("  {:<28}{:>16.10g}  bulk {:.10g}, kinematic {:.10g} (weight w = {:.10g}{})\n",
                        "shear viscosity (at T)", m.viscosity.shear, m.viscosity.bulk, m.viscosity.kinematic,
                        m.viscosity.weight, probed.model.dissipation_enabled ? "" : "; no [dissipation]");
    text += fmt::format("  {:<28}{:>16.10g}  the mixed model at T, relaxed (unrelaxed {:.10g}, largest force "
                        "left {:.2g})\n",
                        "surface energy (at T)", m.surface_at_temperature.energy,
                        m.surface_at_temperature.unrelaxed, m.surface_at_temperature.largest_force);
    const char* area = dim == 2 ? "length" : "area";
    text += fmt::format("\n  material constants (independent of T)\n");
    text += fmt::format("  {:<28}{:>16.10g}  per unit {}, {}, relaxed ({} particles; unrelaxed {:.10g})\n",
                        "surface energy (T = 0)", m.surface.energy, area, m.surface.plane, m.surface.particles,
                        m.surface.unrelaxed);
    text += fmt::format("  {:<28}{:>16.10g}  the many-body energy alone (alpha = 0), relaxed (unrelaxed {:.10g})\n",
                        "surface energy, liquid", m.liquid_surface.energy, m.liquid_surface.unrelaxed);
    text += fmt::format("  {:<28}{:>16.10g}  shear modulus at half its T = 0 value\n", "melting temperature",
                        m.melting.temperature);
    text += fmt::format("  {:<28}{:>16.10g}  to {:.10g}\n", "melting range (alpha 1 -> 0)", m.melting.solidus,
                        m.melting.liquidus);
    text += fmt::format("  {:<28}{:>16.10g}  per particle ({:.10g} per unit mass), consistent closure\n",
                        "latent heat", m.melting.latent_heat, m.melting.latent_heat / m.mass);
    text += fmt::format("  {:<28}{:>16.10g}  heat capacity per {} {:.10g}, diffusivity {:.10g}\n",
                        "heat conductivity", m.thermal.conductivity, dim == 2 ? "area" : "volume",
                        m.thermal.capacity_per_volume, m.thermal.diffusivity);
    return text;
}

int run_probe(const ProbeOptions& options) {
    const Case probed = load_case_input(options.case_path, options.overrides);
    const System system = build_system_input(probed);
    const double temperature = uniform_temperature(
        probed, system, options.temperature_given ? &options.temperature : nullptr, "probe's perfect lattice");
    const ProbeResult result = probe_potential(probed.potential, probed.system.dimension, temperature);
    const MaterialConstants constants = material_constants(probed, system, temperature);
    std::cout << (options.json ? format_json(result, constants) : format_table(probed, result, constants));
    return exit_success;
}

}  // namespace

Command add_probe_command(CLI::App& program) {
    auto options = std::make_shared<ProbeOptions>();
    CLI::App* probe = program.add_subcommand(
        "probe", "Static properties of the case's potential on its perfect reference lattice "
                 "(hex in 2D, fcc in 3D): zero-pressure spacing, energies, bulk and shear moduli; surface "
                 "energy, melting temperature and range, latent heat, heat conduction constants and viscosities");
    add_case_arguments(probe, options->case_path, options->overrides);
    probe->add_option_function<double>(
        "--temperature,-T",
        [options](double value) {
            options->temperature = value;
            options->temperature_given = true;
        },
        "uniform temperature (default: the initial state's, their mean when they differ)");
    probe->add_flag("--json", options->json, "print one JSON object instead of a table");
    return Command{probe, [options] { return run_probe(*options); }};
}

}  // namespace mesotherm::cli
