#include "mesotherm/io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "io/hdf5_handle.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/io/h5md_writer.hpp"
#include "mesotherm/io/xdmf.hpp"

namespace mesotherm {

namespace {

using hdf5::Handle;

constexpr int checkpoint_format_version = 1;

std::string describe(const std::string& path) { return "checkpoint '" + path + "'"; }

/// Forces @p path's contents (a file or a directory) to stable storage.
void sync_to_disk(const std::string& path, bool directory) {
    const int descriptor = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
    if (descriptor < 0) throw Error("cannot open '" + path + "' to sync it: " + std::strerror(errno));
    const int status = ::fsync(descriptor);
    const int saved_errno = errno;
    ::close(descriptor);
    if (status != 0) throw Error("cannot fsync '" + path + "': " + std::strerror(saved_errno));
}

std::string directory_of(const std::string& path) {
    const auto slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

/// Adds the /checkpoint group (what H5MD has no place for) to the closed file @p path.
void write_checkpoint_group(const std::string& path, const CheckpointData& data) {
    hdf5::QuietErrors quiet;
    hdf5::require_free_space(path, 64 * (data.extra.size() + data.counters.size() + 4));
    Handle file = hdf5::checked(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose,
                                "cannot reopen '" + path + "'");
    {
        Handle group = hdf5::create_group(file.get(), "checkpoint");
        hdf5::write_attribute(group.get(), "format_version", std::int64_t{checkpoint_format_version});
        Handle extra = hdf5::create_group(group.get(), "extra");
        for (const auto& [name, value] : data.extra) hdf5::write_attribute(extra.get(), name, value);
        Handle counters = hdf5::create_group(group.get(), "counters");
        for (const auto& [name, value] : data.counters) hdf5::write_attribute(counters.get(), name, value);
        // The frame holds positions wrapped into the box; these are the exact (unwrapped)
        // ones, so a restart continues from bit-identical positions.
        const std::vector<hsize_t> shape{static_cast<hsize_t>(data.x.cols()), static_cast<hsize_t>(data.x.rows())};
        hdf5::write_double_dataset(group.get(), "position", shape, data.x.data());
    }
    if (!file.reset()) hdf5::check(-1, "cannot close '" + path + "'");
}

void write_temporary(const std::string& temporary, const CheckpointData& data) {
    H5mdWriterOptions options;
    options.author = data.author;
    options.write_xdmf = false;  // the sidecar must name the final file, so it comes after the rename
    options.case_text = data.case_text;
    H5mdWriter writer(temporary, data.box, data.masses, options);
    writer.append_frame(data.step, data.time, data.x, data.v, data.T);
    if (!data.observables.empty()) writer.append_observables(data.step, data.time, data.observables);
    writer.close();
    write_checkpoint_group(temporary, data);
    sync_to_disk(temporary, false);
}

void require_finite(const Eigen::Ref<const Matrix>& values, const std::string& source, const char* quantity) {
    for (Eigen::Index i = 0; i < values.size(); ++i)
        if (!std::isfinite(values.data()[i]))
            throw Error(source + ": " + quantity + " of particle " + std::to_string(i / values.rows()) +
                        " is not finite");
}

}  // namespace

void validate_checkpoint(const CheckpointData& data, const std::string& source) {
    try {
        data.box.validate();
    } catch (const Error& error) {
        throw Error(source + ": " + error.what());
    }
    const auto d = static_cast<Eigen::Index>(data.box.dim);
    const Eigen::Index n = data.masses.size();
    auto require_shape = [&](const char* what, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows) {
        if (rows != want_rows || cols != n)
            throw Error(source + ": " + what + " has shape " + std::to_string(rows) + " x " + std::to_string(cols) +
                        ", expected " + std::to_string(want_rows) + " x " + std::to_string(n) +
                        " (dimension x particles)");
    };
    if (n < 1) throw Error(source + ": no particles");
    require_shape("x", data.x.rows(), data.x.cols(), d);
    require_shape("v", data.v.rows(), data.v.cols(), d);
    if (data.T.size() != n)
        throw Error(source + ": T has " + std::to_string(data.T.size()) + " entries, expected " + std::to_string(n));
    if (!std::isfinite(data.time)) throw Error(source + ": time is not finite");
    require_finite(data.x, source, "position");
    require_finite(data.v, source, "velocity");
    require_finite(data.T.transpose(), source, "temperature");
    for (Eigen::Index i = 0; i < n; ++i)
        if (!(std::isfinite(data.masses[i]) && data.masses[i] > 0.0))
            throw Error(source + ": mass of particle " + std::to_string(i) + " is " + std::to_string(data.masses[i]) +
                        " (must be finite and positive)");
    for (const auto& [name, value] : data.extra) {
        if (name.empty()) throw Error(source + ": an extra value has an empty name");
        if (!std::isfinite(value)) throw Error(source + ": extra value '" + name + "' is not finite");
    }
    for (const auto& entry : data.counters)
        if (entry.first.empty()) throw Error(source + ": a counter has an empty name");
}

void write_checkpoint(const std::string& path, const CheckpointData& data, const CheckpointOptions& options) {
    validate_checkpoint(data, describe(path));
    const std::string temporary = path + ".tmp-" + std::to_string(::getpid());
    try {
        write_temporary(temporary, data);
        // rename() is atomic: readers (and a restart after a crash) see the old file or the new one.
        if (std::rename(temporary.c_str(), path.c_str()) != 0)
            throw Error("cannot rename '" + temporary + "': " + std::strerror(errno));
        sync_to_disk(directory_of(path), true);  // makes the rename itself durable
    } catch (const Error& error) {
        std::remove(temporary.c_str());
        throw Error(describe(path) + ": " + error.what());
    }
    if (options.write_xdmf) write_xdmf_for(path);
}

CheckpointData read_checkpoint(const std::string& path) {
    const std::string source = describe(path);
    CheckpointData data;
    try {
        const H5mdReader reader(path);
        if (reader.frame_count() != 1)
            throw Error("holds " + std::to_string(reader.frame_count()) + " frames, a checkpoint has exactly one");
        H5mdFrame frame = reader.read_frame(0);
        data.time = frame.time;
        data.step = frame.step;
        data.box = reader.box();
        data.masses = reader.masses();
        data.x = std::move(frame.positions);
        data.v = std::move(frame.velocities);
        data.T = std::move(frame.temperatures);
        data.case_text = reader.case_text();

        hdf5::QuietErrors quiet;
        Handle file = hdf5::checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "cannot open");
        if (!hdf5::path_exists(file.get(), "checkpoint")) throw Error("not a checkpoint (no /checkpoint group)");
        Handle group = hdf5::open_group(file.get(), "checkpoint");
        const std::int64_t version = hdf5::read_int64_attribute(group.get(), "format_version");
        if (version != checkpoint_format_version)
            throw Error("unsupported checkpoint format_version " + std::to_string(version));
        Handle extra = hdf5::open_group(group.get(), "extra");
        for (const std::string& name : hdf5::attribute_names(extra.get()))
            data.extra[name] = hdf5::read_double_attribute(extra.get(), name);
        Handle counters = hdf5::open_group(group.get(), "counters");
        for (const std::string& name : hdf5::attribute_names(counters.get()))
            data.counters[name] = hdf5::read_int64_attribute(counters.get(), name);
        if (hdf5::path_exists(group.get(), "position")) {
            Handle position = hdf5::open_dataset(group.get(), "position");
            const std::vector<double> exact = hdf5::read_doubles(
                position.get(), static_cast<std::size_t>(data.x.size()), "/checkpoint/position");
            data.x = Eigen::Map<const Matrix>(exact.data(), data.x.rows(), data.x.cols());
        }
    } catch (const Error& error) {
        throw Error(source + ": " + error.what());
    }
    validate_checkpoint(data, source);
    return data;
}

}  // namespace mesotherm
