#pragma once
/// @file case_file.hpp
/// @brief Case files: a TOML description of a run, read strictly into plain structs.
///
/// Every key is declared once (src/io/case_schema.hpp) and documented in docs/case-files.md
/// (mesotherm/io/case_schema.hpp lists them). Reading is strict: an unknown section or key, a
/// value of the wrong type or out of range is a mesotherm::Error whose one-line message names
/// the file, the key as `section.key` and the problem. Reading also builds the
/// initial System once (build_system), so overlapping particles, a group that selects no
/// particle or a bad initial_state file are reported before any command writes a file.

#include <cstdint>
#include <string>
#include <vector>

#include "mesotherm/body.hpp"
#include "mesotherm/integrator.hpp"
#include "mesotherm/lattice.hpp"
#include "mesotherm/model_options.hpp"
#include "mesotherm/physics/material.hpp"
#include "mesotherm/physics/potential_params.hpp"
#include "mesotherm/run_options.hpp"
#include "mesotherm/system.hpp"

namespace mesotherm {

/// `system.thermal_velocity`: random initial velocities with zero total momentum.
struct ThermalVelocitySpec {
    bool enabled = false;        ///< the key is present
    bool by_speed = false;       ///< true: scaled to an RMS speed, false: to a kinetic temperature
    double temperature = 0.0;    ///< kinetic temperature: (1/N) sum m v^2 = D T (k_B = 1)
    double speed = 0.0;          ///< RMS speed sqrt((1/N) sum |v|^2)
    std::uint64_t seed = 1;      ///< seed of the random generator (same seed: same velocities)
};

/// The `[system]` section: what is simulated and its initial state.
struct SystemSpec {
    int dimension = 2;           ///< 2 or 3
    LatticeSpec lattice;         ///< kind, cells, spacing, boundary (unused z entries: 1 cell, periodic)
    double mass = 1.0;           ///< mass of every particle (lattice only)
    double temperature = 0.0;    ///< initial uniform temperature
    bool temperature_given = false;  ///< system.temperature was set (overrides an initial_state's)
    ThermalVelocitySpec thermal_velocity;  ///< random initial velocities, when enabled
    /// H5MD file of the initial state (absolute path), instead of a lattice; empty: a lattice.
    std::string initial_state;
    std::int64_t initial_frame = -1;  ///< frame of initial_state (negative counts from the end)
    /// `system.box` was given: the box is box_lo..box_hi (with lattice.boundary) and holds no
    /// lattice block, only bodies.
    bool box_given = false;
    Vec3 box_lo = Vec3::Zero();  ///< lower corner of system.box
    Vec3 box_hi = Vec3::Zero();  ///< upper corner of system.box
};

/// One `[[material]]`: what a body's particles are made of (docs/materials.md).
struct MaterialCaseSpec {
    Material material;  ///< melting, dissipation, heat; unset keys take the case's own values
    double mass = 1.0;  ///< mass of each particle of a body made of it (unless the body sets its own)
};

/// One `[[body]]`: a shape filled with a lattice of its own, with its initial state.
struct BodyCaseSpec {
    BodySpec body;                         ///< shape, lattice, mass, temperature, velocity, clearance
    ThermalVelocitySpec thermal_velocity;  ///< random velocities of its own particles, when enabled
    std::string material;                  ///< a [[material]] name; empty: the default material
};

/// One `[[group]]`: a named region of the initial state and what is done to it.
struct GroupSpec {
    Region region;               ///< box coordinates; unbounded where not given
    std::string body;            ///< a [[body]] name: only its particles (inside region); empty: any
    GroupCondition condition;    ///< condition.group is the name
};

/// A case file read into plain structs, with the text it came from.
struct Case {
    std::string name;                     ///< file path (or the name given to parse_case), used in messages
    std::string source_text;              ///< the TOML text exactly as read
    std::vector<std::string> overrides;   ///< the `section.key=value` overrides applied on top, in order
    /// The case as run: every option at its value (overrides applied, defaults written out,
    /// paths absolute) as TOML, from resolved_case_text() (mesotherm/io/case_schema.hpp).
    /// Parsing it again gives the same Case; outputs record it.
    std::string run_text;
    SystemSpec system;                    ///< `[system]`
    PotentialParams potential;            ///< `[potential]`, validated (also in model.potential)
    std::vector<MaterialCaseSpec> materials;  ///< `[[material]]`, in file order
    std::vector<BodyCaseSpec> bodies;     ///< `[[body]]`, in file order
    std::vector<GroupSpec> groups;        ///< `[[group]]`, in file order
    ModelOptions model;                   ///< `[potential]`, `[dissipation]`, `[heat]`, group conditions
    IntegratorOptions integrator;         ///< `[integrator]`, validated
    RunOptions run;                       ///< `[run]`, validated (output resolved to its default)

    /// The TOML text with the overrides appended as comments (for people; run_text is
    /// what reproduces the run).
    std::string annotated_text() const;
};

/// Reads case file @p path, applies @p overrides (each `section.key=value`, the value
/// parsed as TOML; a bare word is taken as a string) and validates everything, including
/// building the initial System once. Throws mesotherm::Error with a one-line message.
Case load_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// As load_case, from TOML text; @p name stands for the file in messages, and relative
/// paths in the text (system.initial_state) are taken relative to its directory.
Case parse_case(const std::string& toml_text, const std::string& name,
                const std::vector<std::string>& overrides = {});

/// The initial System of @p c: the lattice (or the initial_state frame) with masses,
/// temperatures, thermal velocities, then each body placed in file order (place_body), then
/// the groups. Throws mesotherm::Error naming the case file when a group selects no particle
/// or two particles are closer than 0.5 r0. @p placements, when given, receives what
/// happened to each body's sites (how many were dropped as overlapping).
System build_system(const Case& c, std::vector<BodyPlacement>* placements = nullptr);

/// The box of @p c's initial System: system.box, the lattice block's or the initial_state file's.
Box initial_box(const Case& c);

}  // namespace mesotherm
