#pragma once
/// @file h5md_reader.hpp
/// @brief Reads H5MD files written by H5mdWriter (or checkpoints) back into plain arrays.
///
/// Robust to a killed writer: the frame count is the minimum length of step, time and value
/// over the per-frame series, cut at the first step still holding the fill value (see
/// h5md_writer.hpp for why that is exactly the set of completely written frames).

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mesotherm/box.hpp"
#include "mesotherm/io/h5md_writer.hpp"
#include "mesotherm/types.hpp"

namespace mesotherm {

/// One stored frame.
struct H5mdFrame {
    std::int64_t step = 0;          ///< integration step
    double time = 0.0;              ///< simulation time
    Matrix positions;               ///< D x N
    Matrix velocities;              ///< D x N
    Vector temperatures;            ///< N
    std::optional<Matrix> forces;   ///< D x N, when the file stores forces
};

/// One observable's time series.
struct H5mdObservable {
    std::vector<std::int64_t> steps;  ///< integration steps
    std::vector<double> times;        ///< simulation times
    std::vector<double> values;       ///< one value per entry
};

/// An open H5MD file. Every method throws mesotherm::Error naming the file on failure.
class H5mdReader {
public:
    /// Opens @p path read-only; throws when it is missing, not HDF5, or lacks the H5MD
    /// structure mesotherm writes (/h5md version, /particles/all with box, mass, position,
    /// velocity, temperature).
    explicit H5mdReader(const std::string& path);
    /// Opens the H5MD file whose bytes are the @p size bytes at @p data (copied; HDF5's
    /// in-memory driver, nothing touches the disk); @p name stands for the file in messages
    /// and path(). Throws as the path constructor does.
    static H5mdReader from_image(const void* data, std::size_t size, const std::string& name);
    ~H5mdReader();
    /// Takes over the open file of @p other (left empty: only destroy or assign it).
    H5mdReader(H5mdReader&&) noexcept;
    /// Closes this file and takes over the right-hand side's.
    H5mdReader& operator=(H5mdReader&&) noexcept;
    H5mdReader(const H5mdReader&) = delete;
    H5mdReader& operator=(const H5mdReader&) = delete;

    const std::string& path() const;        ///< the file opened
    int dimension() const;                  ///< D
    std::int64_t particle_count() const;    ///< N
    const Box& box() const;                 ///< bounds and boundary kinds
    const Vector& masses() const;           ///< N masses
    bool has_forces() const;                ///< true when a force series is stored

    /// Number of completely written frames, as of opening (a file still being written is
    /// not re-scanned; open a new reader to see later frames).
    std::int64_t frame_count() const;
    /// Step of every complete frame.
    std::vector<std::int64_t> steps() const;
    /// Time of every complete frame.
    std::vector<double> times() const;
    /// Frame @p index (0 <= index < frame_count(); a negative index counts from the end).
    H5mdFrame read_frame(std::int64_t index) const;

    /// Names of the stored per-particle fields (/particles/all/<name>, value [F][N]), sorted.
    std::vector<std::string> particle_scalar_names() const;
    /// Per-particle field @p name of frame @p index (negative counts from the end): N values.
    Vector read_particle_scalar(const std::string& name, std::int64_t index) const;

    /// Names of the stored observables (sorted).
    std::vector<std::string> observable_names() const;
    /// The complete entries of observable @p name.
    H5mdObservable observable(const std::string& name) const;

    /// /parameters/case ("" when absent).
    std::string case_text() const;
    /// The attributes of /parameters/solver (empty when absent).
    SolverStatistics solver_statistics() const;

private:
    struct Impl;
    explicit H5mdReader(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

/// A frame validated for use as the initial state of a run.
struct H5mdState {
    Box box;              ///< box of the file
    Vector masses;        ///< N
    H5mdFrame frame;      ///< the chosen frame
};

/// Reads frame @p index (negative counts from the end) of @p path for restarting and
/// rejects it unless every position, velocity, temperature, force and mass is finite (and
/// masses positive); the message names the file, the frame, the quantity and the particle.
H5mdState read_state(const std::string& path, std::int64_t index = -1);

}  // namespace mesotherm
