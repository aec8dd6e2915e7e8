#pragma once
/// @file command.hpp
/// @brief The shape every `mesotherm` subcommand shares, and the exit-code contract.
///
/// Exit codes: 0 success; 1 a check or computation failed; 2 bad input (a bad case file,
/// override or option), reported as one line "mesotherm: error: <message>" on stderr.

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"

namespace mesotherm::cli {

/// Exit status of a successful command.
constexpr int exit_success = 0;
/// Exit status when a check or computation failed.
constexpr int exit_failure = 1;
/// Exit status for bad input: case file, overrides, options.
constexpr int exit_bad_input = 2;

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

/// load_case, turning every mesotherm::Error into an InputError.
inline Case load_case_input(const std::string& path, const std::vector<std::string>& overrides) {
    try {
        return load_case(path, overrides);
    } catch (const Error& error) {
        throw InputError(error.what());
    }
}

/// `mesotherm probe`: static properties of a case's potential (probe_command.cpp).
Command add_probe_command(CLI::App& program);

}  // namespace mesotherm::cli
