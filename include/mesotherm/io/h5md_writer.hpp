#pragma once
/// @file h5md_writer.hpp
/// @brief Trajectory output in H5MD 1.1 (HDF5), one file per run, safe against a killed process.
///
/// Layout (D = dimension, N = particles, F = frames; see docs/output.md):
///
///     /h5md                      version = [1, 1]
///         author                 name
///         creator                name = "mesotherm", version
///     /particles/all
///         box                    dimension (int), boundary ("periodic" | "none", per axis)
///             edges              step, time, value double[F][D][D] (diag(hi - lo), every frame)
///             lower_corner       double[D]   (mesotherm extension: the box's lower corner)
///             upper_corner       double[D]   (mesotherm extension: the box's upper corner)
///         mass                   double[N]   (fixed)
///         position  velocity     step int64[F], time double[F], value double[F][N][D]
///         temperature            step, time, value double[F][N]
///         (force)                as position, when the first frame carries forces
///         (<field>)              as temperature: per-particle fields given with the frames
///     /observables/<name>        step, time, value double[F]
///     /parameters
///         case                   the case file as TOML text (scalar string)
///         solver                 group; one attribute per statistic (int64 or double)
///
/// The file is created directly at its final path (no temporary name): a run that dies
/// leaves every frame written before its last flush readable.
///
/// Kill safety. Each append writes the `value` and `time` entries of the new frame, flushes
/// the file (H5Fflush), then writes the `step` entries and flushes again. `step` is thus the
/// commit record: a `step` entry is on disk only once the rest of its frame is. Unwritten
/// entries read as fill values (step = INT64_MIN, time and value = NaN). A reader takes the
/// frame count as the minimum length of step, time and value, then stops at the first step
/// equal to the fill value (H5mdReader does this). SWMR is deliberately not used: a
/// crashed SWMR writer leaves status flags that make ordinary readers refuse the file. HDF5
/// file locking is switched off for the writer, so a monitor may open the file while the run
/// proceeds; it sees the state of the last flush (and may need to retry if it catches a flush
/// half done).

#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "mesotherm/box.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// Fill value of `step` datasets: an entry still holding it was never committed.
inline constexpr std::int64_t h5md_unwritten_step = std::numeric_limits<std::int64_t>::min();

/// One solver statistic: a count or a real number.
using SolverStatistic = std::variant<std::int64_t, double>;
/// Solver statistics by name (stored as attributes of /parameters/solver).
using SolverStatistics = std::map<std::string, SolverStatistic>;

/// One per-particle scalar stored with a frame as /particles/all/<name> (value double[F][N]).
struct ParticleScalarField {
    std::string name;   ///< element name: not empty, no '/', not one of mesotherm's own elements
    std::string unit;   ///< H5MD unit attribute; empty: none (dimensionless)
    Vector values;      ///< N values
};

/// The login name of the user running the process ($USER, else the password database, else
/// "unknown"): the default H5MD author.
std::string default_author();

/// Options of an H5MD output file.
struct H5mdWriterOptions {
    std::string author;                 ///< /h5md/author name; empty: the login name (default_author())
    bool write_xdmf = true;             ///< keep the ParaView sidecar `<stem>.xmf` up to date
    std::string case_text;              ///< written to /parameters/case at creation when non-empty
};

/// Writes one H5MD file. Not copyable; movable. Every method throws mesotherm::Error naming
/// the file on failure. The destructor closes the file (swallowing errors; call close() to
/// see them).
class H5mdWriter {
public:
    /// Creates (truncating) @p path for particles with @p masses (N) in @p box and writes the
    /// fixed parts: /h5md, the box, the masses, /parameters (with options.case_text).
    H5mdWriter(const std::string& path, const Box& box, const Vector& masses,
               const H5mdWriterOptions& options = {});
    ~H5mdWriter();
    /// Takes over the open file of @p other (left empty: only destroy or assign it).
    H5mdWriter(H5mdWriter&&) noexcept;
    /// Takes over the right-hand side's file. This writer's own file is released without
    /// the final steps of close() (e.g. the last XDMF update): close() it first.
    H5mdWriter& operator=(H5mdWriter&&) noexcept;
    H5mdWriter(const H5mdWriter&) = delete;
    H5mdWriter& operator=(const H5mdWriter&) = delete;

    /// Appends a frame: positions @p x and velocities @p v (D x N), temperatures @p T (N) and,
    /// optionally, forces (D x N). Whether forces are stored is fixed by the first frame:
    /// later frames must then all carry forces, or none. @p step must increase strictly and
    /// @p time must be finite. The frame is flushed to disk before this returns.
    /// @p scalars, optional, adds per-particle fields; like forces, their names are fixed by
    /// the first frame and every later frame must carry the same ones.
    void append_frame(std::int64_t step, double time, const ConstMatrixRef& x, const ConstMatrixRef& v,
                      const ConstVectorRef& T, const Matrix* forces = nullptr,
                      const std::vector<ParticleScalarField>* scalars = nullptr);

    /// Appends one entry to each observable in @p values (created on first use; a name is
    /// any non-empty string without '/'). Flushed before this returns.
    void append_observables(std::int64_t step, double time, const std::map<std::string, double>& values);

    /// Replaces /parameters/case by @p case_text and the attributes of /parameters/solver by
    /// @p statistics; may be called any number of times (typically once more at the end).
    void write_parameters(const std::string& case_text, const SolverStatistics& statistics);

    /// Flushes HDF5's buffers to the operating system (appends already do this).
    void flush();
    /// Writes the final XDMF sidecar and closes the file; further calls are errors (close
    /// itself may be repeated).
    void close();

    /// Path of the .h5 file.
    const std::string& path() const;
    /// Path of the XDMF sidecar (written only when options.write_xdmf).
    std::string xdmf_path() const;
    /// Frames appended so far.
    std::int64_t frame_count() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace mesotherm
