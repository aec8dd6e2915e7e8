#pragma once
/// @file case_file.hpp
/// @brief Case files: a TOML description of a run, read strictly into plain structs.
///
/// Every key is documented in docs/case-files.md. Reading is strict: an unknown section or
/// key, a value of the wrong type or out of range is a mesotherm::Error whose one-line
/// message names the file, the key as `section.key` and the problem.

#include <string>
#include <vector>

#include "mesotherm/lattice.hpp"
#include "mesotherm/physics/potential_params.hpp"

namespace mesotherm {

/// The `[system]` section: what crystal is built and its initial state.
struct SystemSpec {
    int dimension = 2;           ///< 2 or 3
    LatticeSpec lattice;         ///< kind, cells, spacing, boundary (unused z entries: 1 cell, periodic)
    double mass = 1.0;           ///< mass of every particle
    double temperature = 0.0;    ///< initial uniform temperature
};

/// A case file read into plain structs, with the text it came from.
struct Case {
    std::string name;                     ///< file path (or the name given to parse_case), used in messages
    std::string source_text;              ///< the TOML text exactly as read
    std::vector<std::string> overrides;   ///< the `section.key=value` overrides applied on top, in order
    SystemSpec system;                    ///< `[system]`
    PotentialParams potential;            ///< `[potential]`, validated

    /// The TOML text with the overrides appended as comments, so an output file records
    /// exactly what was run.
    std::string annotated_text() const;
};

/// Reads case file @p path, applies @p overrides (each `section.key=value`, the value
/// parsed as TOML; a bare word is taken as a string) and validates everything.
/// Throws mesotherm::Error with a one-line message on any problem.
Case load_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// As load_case, from TOML text; @p name stands for the file in messages.
Case parse_case(const std::string& toml_text, const std::string& name,
                const std::vector<std::string>& overrides = {});

}  // namespace mesotherm
