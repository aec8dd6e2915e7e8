#pragma once
/// @file command.hpp
/// @brief The shape every `mesotherm` subcommand shares, and the exit-code contract.
///
/// Exit codes: 0 success; 1 a check or computation failed; 130 a run stopped by a signal;
/// 2 bad input (a bad case file,
/// override or option), reported as one line "mesotherm: error: <message>" on stderr.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/simulation.hpp"

namespace mesotherm::cli {

/// Exit status of a successful command.
constexpr int exit_success = 0;
/// Exit status when a check or computation failed.
constexpr int exit_failure = 1;
/// Exit status for bad input: case file, overrides, options.
constexpr int exit_bad_input = 2;
/// Exit status of a run stopped by @p signal: 128 + signal as shells report it (130 for
/// SIGINT, 143 for SIGTERM).
constexpr int exit_status_after_signal(int signal) { return 128 + signal; }

/// Bad input found by a command; main() reports it and exits with exit_bad_input.
class InputError : public Error {
public:
    explicit InputError(const std::string& message) : Error(message) {}
};

/// A registered subcommand: its CLI11 parser and what runs when it is chosen.
struct Command {
    CLI::App* parser = nullptr;
    std::function<int()> run;  ///< returns the exit status; may throw mesotherm::Error
};

/// Adds the positional case file and the repeatable `--set section.key=value` every
/// case-reading command takes.
inline void add_case_arguments(CLI::App* command, std::string& case_path, std::vector<std::string>& overrides) {
    command->add_option("case", case_path, "case file (TOML)")->required();
    command->add_option("--set", overrides, "override a case-file key: section.key=value (value in TOML; repeatable)")
        ->expected(1)
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

/// load_case, turning every mesotherm::Error into an InputError.
inline Case load_case_input(const std::string& path, const std::vector<std::string>& overrides) {
    try {
        return load_case(path, overrides);
    } catch (const Error& error) {
        throw InputError(error.what());
    }
}

/// The same, for a case's TOML text (e.g. from a checkpoint); @p name stands for the file.
inline Case parse_case_input(const std::string& text, const std::string& name,
                             const std::vector<std::string>& overrides) {
    try {
        return parse_case(text, name, overrides);
    } catch (const Error& error) {
        throw InputError(error.what());
    }
}

/// build_system(@p c), turning every mesotherm::Error into an InputError: the one way a
/// command gets the initial System of a case (lattice or initial_state frame, masses,
/// temperatures, velocities, groups).
inline System build_system_input(const Case& c) {
    try {
        return build_system(c);
    } catch (const Error& error) {
        throw InputError(error.what());
    }
}

/// The one temperature at which a command evaluates the potential of @p system (tables of
/// `export lammps`, the lattice of `probe`): @p given when set (it must be >= 0, else an
/// InputError naming --temperature), otherwise the particles' temperature when uniform, else
/// their mean. When the particles' temperatures are not all equal, prints one line
/// "mesotherm: warning: ..." on stderr saying that @p what (e.g. "an eam/alloy table") holds
/// one temperature for all particles (uniform_temperature.cpp).
double uniform_temperature(const Case& c, const System& system, const double* given, const std::string& what);

/// @p value as a TOML string literal, for building `--set key="value"` overrides.
std::string toml_string(const std::string& value);

/// Runs @p simulation as @p run_case says (its run options, its run_text recorded in the
/// output): creates the output directories, shows progress (unless @p quiet), stops cleanly
/// on SIGINT/SIGTERM and prints the summary. Returns 0, 1 (solver failure) or 130 (stopped).
/// Shared by `run` and `restart` (run_command.cpp): @p first_step is the H5MD step of the
/// starting state (a checkpoint's for restart), from which progress counts steps; when
/// @p restarted, the summary says "mesotherm restart" and splits the energy budget into
/// totals since the first start and changes since the restart; @p observables_at_start
/// continues a checkpoint's cumulative observables (observables_from_checkpoint).
int execute_run(Simulation& simulation, const Case& run_case, std::int64_t first_step, bool quiet,
                bool restarted = false, const std::map<std::string, double>& observables_at_start = {});

/// `mesotherm probe`: static properties of a case's potential (probe_command.cpp).
Command add_probe_command(CLI::App& program);
/// `mesotherm run`: integrate a case, writing H5MD frames and checkpoints (run_command.cpp).
Command add_run_command(CLI::App& program);
/// `mesotherm info`: what an H5MD output or checkpoint holds (info_command.cpp).
Command add_info_command(CLI::App& program);
/// `mesotherm restart`: continue a run from its checkpoint (restart_command.cpp).
Command add_restart_command(CLI::App& program);
/// `mesotherm check`: analytic Jacobian against finite differences (check_command.cpp).
Command add_check_command(CLI::App& program);
/// `mesotherm resolve`: the case with every option resolved, as TOML (schema_command.cpp).
Command add_resolve_command(CLI::App& program);
/// `mesotherm schema` (hidden): the case-file option tables of the docs (schema_command.cpp).
Command add_schema_command(CLI::App& program);

}  // namespace mesotherm::cli
