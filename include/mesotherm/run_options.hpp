#pragma once
/// @file run_options.hpp
/// @brief The `[run]` section of a case: how long a run lasts, how often it writes, and where.

#include <string>
#include <vector>

#include "mesotherm/observables.hpp"

namespace mesotherm {

/// The `[run]` section: how long, how often to write, and where.
struct RunOptions {
    double t_end = 1.0;                 ///< final time (> start time)
    double output_interval = 0.1;       ///< time between frames (> 0); t_end always gets a frame
    std::string output = "mesotherm.h5";///< H5MD file; an XDMF sidecar `<stem>.xmf` goes next to it
    double checkpoint_interval = 0.0;   ///< time between checkpoints; 0: only at the end or on a stop
    std::string checkpoint;             ///< checkpoint file; empty: `<output stem>.checkpoint.h5`
    bool write_forces = false;          ///< add /particles/all/force to every frame
    /// Per-particle fields added to every frame as /particles/all/<name> (names of
    /// particle_field_catalog(): phase, potential_energy, density, heating_power, strain_rate).
    std::vector<std::string> fields;
    /// Planes and regions measured with every frame (`run.observables`), beside the energies and
    /// the per-group observables every run writes (mesotherm/observables.hpp).
    std::vector<ObservableSpec> observables;
    std::string author;                 ///< H5MD author of outputs and checkpoints; empty: the login name
    int progress_reports_per_frame = 4; ///< how often between frames hooks.on_progress is called

    /// Throws mesotherm::Error naming the key (`run.t_end`, ...) when a value is out of range.
    void validate() const;
    /// The checkpoint path actually used.
    std::string checkpoint_path() const;
};

}  // namespace mesotherm
