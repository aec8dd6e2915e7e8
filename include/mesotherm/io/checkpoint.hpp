#pragma once
/// @file checkpoint.hpp
/// @brief Restart files: one-frame H5MD files written atomically, plus what a restart needs.
///
/// A checkpoint is a valid H5MD file (H5mdReader and, through its sidecar, ParaView read
/// it) with one frame, the case text in /parameters/case and a /checkpoint group holding
///
///     /checkpoint            format_version = 1
///         extra              one double attribute per entry (e.g. accumulated energy flows)
///         counters           one int64 attribute per entry
///
/// Atomicity: the file is written to `<path>.tmp-<pid>`, fsync'ed, renamed over @p path and
/// the directory fsync'ed. An existing checkpoint is therefore either left untouched or
/// replaced by a complete new one, whatever happens during the write (an error, SIGKILL,
/// even a power cut); on an error the temporary file is removed.

#include <cstdint>
#include <map>
#include <string>

#include "mesotherm/box.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// Everything a restart needs.
struct CheckpointData {
    double time = 0.0;                              ///< simulation time
    std::int64_t step = 0;                          ///< integration step
    Box box;                                        ///< simulation box
    Vector masses;                                  ///< N
    Matrix x;                                       ///< positions, D x N
    Matrix v;                                       ///< velocities, D x N
    Vector T;                                       ///< temperatures, N
    std::string case_text;                          ///< the case file (TOML)
    std::map<std::string, double> extra;            ///< named reals, e.g. accumulated energy flows
    std::map<std::string, std::int64_t> counters;   ///< named counts, e.g. solver statistics
    std::map<std::string, double> observables;      ///< written as /observables (one entry each); not read back
    std::string author;                             ///< /h5md/author name; empty: the login name
};

/// Options of write_checkpoint.
struct CheckpointOptions {
    bool write_xdmf = true;   ///< also (atomically) write the ParaView sidecar `<stem>.xmf`
};

/// Validates @p data (consistent sizes, finite values, positive masses, a valid box) and
/// writes it atomically to @p path. Throws mesotherm::Error naming the file.
void write_checkpoint(const std::string& path, const CheckpointData& data, const CheckpointOptions& options = {});

/// Reads and validates checkpoint @p path; throws mesotherm::Error naming the file and what
/// is wrong (missing, not a checkpoint, inconsistent sizes, a non-finite value).
CheckpointData read_checkpoint(const std::string& path);

/// Throws mesotherm::Error, naming @p source, unless @p data is consistent and finite.
void validate_checkpoint(const CheckpointData& data, const std::string& source);

}  // namespace mesotherm
