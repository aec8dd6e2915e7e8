// `mesotherm probe CASE.toml`: spacing, energies and affine moduli of the case's potential
// on its perfect reference lattice, as a table or as one JSON object.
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

std::string format_json(const ProbeResult& result) {
    const std::vector<std::pair<const char*, double>> fields = {
        {"temperature", result.temperature}, {"spacing", result.spacing},
        {"energy_pair", result.energy_pair}, {"energy_many", result.energy_many},
        {"kernel_exponent", result.kernel_exponent},
        {"bulk_pair", result.bulk_pair},     {"bulk_many", result.bulk_many},
        {"bulk_mix", result.bulk_mix},       {"shear_pair", result.shear_pair},
        {"shear_many", result.shear_many},   {"shear_mix", result.shear_mix},
    };
    std::string text = "{";
    for (std::size_t i = 0; i < fields.size(); ++i)
        text += fmt::format("{}\"{}\": {}", i == 0 ? "" : ", ", fields[i].first,
                            json_number(fields[i].second));
    return text + "}\n";
}

std::string format_table(const Case& probed, const ProbeResult& result) {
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
    return text;
}

int run_probe(const ProbeOptions& options) {
    const Case probed = load_case_input(options.case_path, options.overrides);
    const System system = build_system_input(probed);
    const double temperature = uniform_temperature(
        probed, system, options.temperature_given ? &options.temperature : nullptr, "probe's perfect lattice");
    const ProbeResult result = probe_potential(probed.potential, probed.system.dimension, temperature);
    std::cout << (options.json ? format_json(result) : format_table(probed, result));
    return exit_success;
}

}  // namespace

Command add_probe_command(CLI::App& program) {
    auto options = std::make_shared<ProbeOptions>();
    CLI::App* probe = program.add_subcommand(
        "probe", "Static properties of the case's potential on its perfect reference lattice "
                 "(hex in 2D, fcc in 3D): zero-pressure spacing, energies, bulk and shear moduli");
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
