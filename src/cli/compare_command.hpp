#pragma once
/// @file compare_command.hpp
/// @brief `mesotherm compare`: every method at every tolerance against a tight reference.

#include <CLI/CLI.hpp>

#include "command.hpp"

namespace mesotherm::cli {

/// `mesotherm compare CASE.toml --methods M1,M2,... --rtol R1,R2,... [--reference-rtol 1e-10]
/// [--csv FILE] [--plot FILE.png] [--reference-cache FILE] [--repeats K] [--set k=v]...`
/// (compare_command.cpp, docs/comparing.md).
Command add_compare_command(CLI::App& program);

}  // namespace mesotherm::cli
