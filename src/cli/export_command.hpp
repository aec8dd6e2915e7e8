#pragma once
/// @file export_command.hpp
/// @brief `mesotherm export lammps`: a case's potential and crystal as LAMMPS input files.

#include <CLI/CLI.hpp>

#include "command.hpp"

namespace mesotherm::cli {

/// `mesotherm export lammps CASE.toml --potential FILE.eam.alloy --data FILE.data
/// [--temperature T] [--set k=v]...`: writes the case's conservative potential at uniform T as a
/// setfl table for `pair_style eam/alloy` and its [system] crystal as an `atom_style atomic`
/// data file (export_command.cpp, docs/lammps.md).
Command add_export_command(CLI::App& program);

}  // namespace mesotherm::cli
