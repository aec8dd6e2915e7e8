// The `mesotherm` program: one CLI11 subcommand per file in this folder.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "command.hpp"
#include "compare_command.hpp"
#include "export_command.hpp"
#include "parallel_session.hpp"

#ifndef MESOTHERM_VERSION
#define MESOTHERM_VERSION "0.1.0"  // the project() version in CMakeLists.txt
#endif

namespace {

using namespace mesotherm::cli;

// Messages go on one line so scripts can grep them.
int report(const std::string& message, int status) {
    if (!this_process_prints()) return status;
    std::string line = message;
    for (char& c : line)
        if (c == '\n') c = ' ';
    std::cerr << "mesotherm: error: " << line << '\n';
    return status;
}

int run_program(int argc, char** argv) {
    CLI::App program{"mesotherm: particle systems that melt and freeze (Ostermeyer & Popov 1999)",
                     "mesotherm"};
    program.set_version_flag("--version", std::string("mesotherm ") + MESOTHERM_VERSION);
    program.require_subcommand(1);

    std::vector<Command> commands;
    commands.push_back(add_run_command(program));
    commands.push_back(add_restart_command(program));
    commands.push_back(add_info_command(program));
    commands.push_back(add_check_command(program));
    commands.push_back(add_probe_command(program));
    commands.push_back(add_compare_command(program));
    commands.push_back(add_export_command(program));
    commands.push_back(add_resolve_command(program));
    commands.push_back(add_schema_command(program));

    try {
        program.parse(argc, argv);
    } catch (const CLI::ParseError& error) {
        if (error.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success))
            return program.exit(error);  // --help, --version: printed on stdout
        return report(std::string(error.what()) + " (see mesotherm --help)", exit_bad_input);
    }

    for (const Command& command : commands) {
        if (!command.parser->parsed()) continue;
        const std::string name = command.parser->get_name();
        if (parallel_session().world() != nullptr && name != "run" && name != "restart")
            return report("'mesotherm " + name + "' runs on one process; only run and restart take mpirun -np P",
                          exit_bad_input);
        return command.run();
    }
    return report("no command given (see mesotherm --help)", exit_bad_input);
}

}  // namespace

int main(int argc, char** argv) {
    std::unique_ptr<ParallelSession> session;
    try {
        session = std::make_unique<ParallelSession>();
    } catch (const std::exception& error) {
        return report(error.what(), exit_failure);
    }
    set_parallel_session(session.get());
    // Under mpirun every process fails alike (the library agrees on failures): rank 0 reports.
    int status = exit_failure;
    try {
        status = run_program(argc, argv);
    } catch (const InputError& error) {
        status = report(error.what(), exit_bad_input);
    } catch (const std::exception& error) {
        status = report(error.what(), exit_failure);
    }
    set_parallel_session(nullptr);
    session.reset();  // MPI_Finalize, after every simulation is gone
    return status;
}
