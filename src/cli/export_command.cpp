// `mesotherm export lammps CASE.toml --potential F --data F`: the case's potential at uniform T
// as an eam/alloy table and its initial state (lattice or initial_state frame) as a LAMMPS data file (docs/lammps.md).
#include "export_command.hpp"

#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mesotherm/io/lammps_export.hpp"
#include "mesotherm/physics/mixing.hpp"
#include "mesotherm/system.hpp"

namespace mesotherm::cli {
namespace {

struct ExportOptions {
    std::string case_path;
    std::string potential_path;
    std::string data_path;
    double temperature = 0.0;
    bool temperature_given = false;
    std::vector<std::string> overrides;
};

int run_export_lammps(const ExportOptions& options) {
    const Case exported = load_case_input(options.case_path, options.overrides);
    // The case's real initial state: lattice or initial_state frame, masses, velocities.
    const System system = build_system_input(exported);
    const double temperature = uniform_temperature(
        exported, system, options.temperature_given ? &options.temperature : nullptr, "an eam/alloy table");

    // One eam/alloy element carries one pair weight: materials melting apart cannot share it.
    const double alpha = pair_weight(exported.potential, temperature).value;
    for (const MaterialAssignment& m : exported.model.materials) {
        PotentialParams own = exported.potential;
        own.Tm = m.material.Tm;
        own.width = m.material.width;
        if (pair_weight(own, temperature).value != alpha)
            throw InputError(fmt::format("{}: material '{}' has the pair weight {} at T = {} where the default has {}: "
                                         "the export writes one eam/alloy element, one pair weight",
                                         exported.name, m.material.name, pair_weight(own, temperature).value,
                                         temperature, alpha));
    }
    LammpsExportOptions export_options;
    export_options.comment = exported.name + (exported.overrides.empty() ? "" : " (with --set overrides)") +
                             fmt::format(", T = {}", temperature);
    // A file that cannot be written is an input problem too (a bad path given on the command line).
    try {
        export_lammps(exported.potential, exported.system.dimension, temperature, system, options.potential_path,
                      options.data_path, export_options);
    } catch (const Error& error) {
        throw InputError(error.what());
    }
    std::cout << fmt::format("wrote {} ({} atoms, boundary {}) and {} (T = {}); in LAMMPS: units lj, dimension {}, "
                             "pair_style eam/alloy, pair_coeff * * {} {}\n",
                             options.data_path, system.size(), lammps_boundary(system.box()), options.potential_path,
                             temperature, exported.system.dimension, options.potential_path, export_options.element);
    return exit_success;
}

}  // namespace

Command add_export_command(CLI::App& program) {
    auto options = std::make_shared<ExportOptions>();
    CLI::App* exporter = program.add_subcommand("export", "Write a case in another program's formats");
    exporter->require_subcommand(1);
    CLI::App* lammps = exporter->add_subcommand(
        "lammps", "The case's potential at uniform T as a LAMMPS eam/alloy (setfl) file and its initial state "
                  "(lattice or system.initial_state) as an atom_style atomic data file (units lj)");
    add_case_arguments(lammps, options->case_path, options->overrides);
    lammps->add_option("--potential", options->potential_path, "setfl file to write (FILE.eam.alloy)")->required();
    lammps->add_option("--data", options->data_path, "LAMMPS data file to write (FILE.data)")->required();
    lammps->add_option_function<double>(
        "--temperature,-T",
        [options](double value) {
            options->temperature = value;
            options->temperature_given = true;
        },
        "uniform temperature of the tables (default: the initial state's, their mean when they differ)");
    // main() runs the command whose parser was parsed: the outer `export` (the inner one is required).
    return Command{exporter, [options] { return run_export_lammps(*options); }};
}

}  // namespace mesotherm::cli
