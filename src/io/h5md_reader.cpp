#include "mesotherm/io/h5md_reader.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <sstream>

#include "io/h5md_names.hpp"
#include "io/hdf5_handle.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {

namespace {

using hdf5::Handle;

/// The three datasets of one open time series.
struct OpenSeries {
    Handle step;
    Handle time;
    Handle value;
};

OpenSeries open_series(hid_t location, const std::string& path) {
    if (!hdf5::path_exists(location, path)) throw Error("missing time series '" + path + "'");
    OpenSeries series;
    series.step = hdf5::open_dataset(location, path + "/step");
    series.time = hdf5::open_dataset(location, path + "/time");
    series.value = hdf5::open_dataset(location, path + "/value");
    // Once per series, not per frame: the check walks the chunk index, which grows with the frames.
    for (const auto& [dataset, name] : {std::pair{&series.step, "step"}, {&series.time, "time"}, {&series.value, "value"}})
        hdf5::require_storage_within_file(dataset->get(), "'" + path + "/" + name + "'");
    return series;
}

std::vector<std::int64_t> read_int64s(hid_t dataset, hsize_t count) {
    std::vector<std::int64_t> values(static_cast<std::size_t>(count));
    if (count == 0) return values;
    Handle file_space = hdf5::checked_space(H5Dget_space(dataset), "cannot get a dataset's space");
    const hsize_t start = 0;
    hdf5::check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &start, nullptr, &count, nullptr),
                "cannot select steps");
    Handle memory_space = hdf5::checked_space(H5Screate_simple(1, &count, nullptr), "cannot create a memory space");
    hdf5::check(H5Dread(dataset, H5T_NATIVE_INT64, memory_space.get(), file_space.get(), H5P_DEFAULT, values.data()),
                "cannot read steps");
    return values;
}

/// Reads entries [first, first + count) of @p dataset (first axis) as doubles into @p out,
/// which must hold count times the size of one entry.
void read_entries_into(hid_t dataset, hsize_t first, hsize_t count, double* out) {
    std::vector<hsize_t> dims = hdf5::dataset_dims(dataset);
    std::vector<hsize_t> start(dims.size(), 0), counts = dims;
    start[0] = first;
    counts[0] = count;
    if (count == 0) return;
    Handle file_space = hdf5::checked_space(H5Dget_space(dataset), "cannot get a dataset's space");
    hdf5::check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, counts.data(), nullptr),
                "cannot select entries");
    Handle memory_space = hdf5::checked_space(
        H5Screate_simple(static_cast<int>(counts.size()), counts.data(), nullptr), "cannot create a memory space");
    hdf5::check(H5Dread(dataset, H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT, out),
                "cannot read entries");
}

/// As read_entries_into, for entries that are scalars.
std::vector<double> read_scalar_entries(hid_t dataset, hsize_t first, hsize_t count) {
    if (hdf5::dataset_dims(dataset).size() != 1) throw Error("expected a one-dimensional series");
    std::vector<double> values(static_cast<std::size_t>(count));
    read_entries_into(dataset, first, count, values.data());
    return values;
}

/// Complete entries of a series: the shortest of its datasets, cut at the first uncommitted step.
hsize_t complete_entries(const OpenSeries& series) {
    const hsize_t length = std::min({hdf5::dataset_dims(series.step.get()).at(0),
                                     hdf5::dataset_dims(series.time.get()).at(0),
                                     hdf5::dataset_dims(series.value.get()).at(0)});
    const std::vector<std::int64_t> steps = read_int64s(series.step.get(), length);
    const auto uncommitted = std::find(steps.begin(), steps.end(), h5md_unwritten_step);
    return static_cast<hsize_t>(uncommitted - steps.begin());
}

bool file_exists(const std::string& path) {
    struct stat status {};
    return ::stat(path.c_str(), &status) == 0;
}

}  // namespace

struct H5mdReader::Impl {
    std::string path;
    Handle file;
    Box box;
    Vector masses;
    std::int64_t particle_count = 0;
    OpenSeries position, velocity, temperature;
    std::optional<OpenSeries> image, force, edges;  // edges: a time-dependent box
    std::vector<std::pair<std::string, OpenSeries>> scalars;  // per-particle fields, by name
    hsize_t frames = 0;

    /// An error already prefixed with the file's name: guarded() passes it on unchanged.
    struct FileError : Error {
        using Error::Error;
    };

    [[noreturn]] void fail(const std::string& what) const { throw FileError("H5MD file '" + path + "': " + what); }

    template <class Action>
    auto guarded(Action action) const {
        hdf5::QuietErrors quiet;
        try {
            return action();
        } catch (const FileError&) {
            throw;
        } catch (const Error& error) {
            fail(error.what());
        }
    }

    void open_file();
    void open_image(const void* data, std::size_t size);
    /// After opening: the H5MD structure, box and particle series.
    void read_structure();
    void check_h5md();
    void read_box();
    void open_particles();
};

void H5mdReader::Impl::read_structure() {
    check_h5md();
    read_box();
    open_particles();
}

void H5mdReader::Impl::open_file() {
    if (!file_exists(path)) fail("no such file");
    if (H5Fis_hdf5(path.c_str()) <= 0) fail("not an HDF5 file");
    const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id < 0) fail("cannot open: " + hdf5::last_error_description());
    file = Handle(id, H5Fclose);
}

void H5mdReader::Impl::open_image(const void* data, std::size_t size) {
    if (size == 0) fail("not an HDF5 file (no bytes)");
    // The core driver without a backing store, as H5LTopen_file_image does: HDF5 reads a
    // copy of the bytes and never the disk.
    const Handle access = hdf5::checked_plist(H5Pcreate(H5P_FILE_ACCESS), "cannot create a file access list");
    hdf5::check(H5Pset_fapl_core(access.get(), 64 * 1024, 0), "cannot select the in-memory driver");
    hdf5::check(H5Pset_file_image(access.get(), const_cast<void*>(data), size), "cannot set the file image");
    // HDF5 takes two open files of one name for the same file, so the name it sees is unique
    // to this reader (the name given is kept for messages).
    const std::string unique_name = path + "#image-" + std::to_string(reinterpret_cast<std::uintptr_t>(this));
    const hid_t id = H5Fopen(unique_name.c_str(), H5F_ACC_RDONLY, access.get());
    if (id < 0) fail("cannot open: " + hdf5::last_error_description());
    file = Handle(id, H5Fclose);
}

void H5mdReader::Impl::check_h5md() {
    if (!hdf5::path_exists(file.get(), "h5md")) fail("not an H5MD file (no /h5md group)");
    Handle h5md = hdf5::open_group(file.get(), "h5md");
    if (!hdf5::has_attribute(h5md.get(), "version")) fail("not an H5MD file (/h5md has no version)");
    const std::vector<int> version = hdf5::read_int_attribute(h5md.get(), "version");
    if (version.size() != 2 || version[0] != 1) {
        std::ostringstream shown;
        for (int part : version) shown << part << ' ';
        fail("unsupported H5MD version " + shown.str() + "(1.x expected)");
    }
    if (!hdf5::path_exists(file.get(), "particles/all")) fail("no /particles/all group");
}

void H5mdReader::Impl::read_box() {
    if (!hdf5::path_exists(file.get(), "particles/all/box/edges")) fail("no /particles/all/box/edges");
    Handle box_group = hdf5::open_group(file.get(), "particles/all/box");
    const std::vector<int> dimension = hdf5::read_int_attribute(box_group.get(), "dimension");
    if (dimension.size() != 1 || (dimension[0] != 2 && dimension[0] != 3))
        fail("box dimension must be 2 or 3");
    box.dim = dimension[0];
    const std::vector<std::string> boundary = hdf5::read_string_attribute(box_group.get(), "boundary");
    if (static_cast<int>(boundary.size()) != box.dim) fail("box boundary has the wrong number of axes");
    std::vector<double> lower(static_cast<std::size_t>(box.dim), 0.0);
    if (hdf5::path_exists(box_group.get(), "lower_corner")) {
        Handle lower_dataset = hdf5::open_dataset(box_group.get(), "lower_corner");
        lower = hdf5::read_doubles(lower_dataset.get(), lower.size(), "box lower_corner (one value per axis)");
    }
    // mesotherm's files keep the fixed upper corner (their edges are time-dependent, for
    // MDAnalysis); other fixed boxes have edges as one dataset.
    std::vector<double> upper(lower);
    if (hdf5::path_exists(box_group.get(), "upper_corner")) {
        Handle upper_dataset = hdf5::open_dataset(box_group.get(), "upper_corner");
        upper = hdf5::read_doubles(upper_dataset.get(), upper.size(), "box upper_corner (one value per axis)");
    } else {
        if (hdf5::path_exists(box_group.get(), "edges/value")) fail("a time-dependent box is not supported");
        Handle edges_dataset = hdf5::open_dataset(box_group.get(), "edges");
        const std::vector<double> edges =
            hdf5::read_doubles(edges_dataset.get(), lower.size(), "box edges (one length per axis)");
        for (int axis = 0; axis < box.dim; ++axis) upper[axis] = lower[axis] + edges[axis];
    }
    for (int axis = 0; axis < box.dim; ++axis) {
        box.boundary[axis] = parse_enum(h5md_boundary_names, boundary[axis], "box boundary");
        box.lo[axis] = lower[axis];
        box.hi[axis] = upper[axis];
    }
    box.validate();
}

void H5mdReader::Impl::open_particles() {
    position = open_series(file.get(), "particles/all/position");
    velocity = open_series(file.get(), "particles/all/velocity");
    temperature = open_series(file.get(), "particles/all/temperature");
    if (hdf5::path_exists(file.get(), "particles/all/force")) force = open_series(file.get(), "particles/all/force");
    if (hdf5::path_exists(file.get(), "particles/all/image")) image = open_series(file.get(), "particles/all/image");
    if (hdf5::path_exists(file.get(), "particles/all/box/edges/value"))
        edges = open_series(file.get(), "particles/all/box/edges");

    const std::vector<hsize_t> shape = hdf5::dataset_dims(position.value.get());
    if (shape.size() != 3 || static_cast<int>(shape[2]) != box.dim)
        fail("position/value must have shape [frames][N][" + std::to_string(box.dim) + "]");
    particle_count = static_cast<std::int64_t>(shape[1]);
    auto check_shape = [&](const OpenSeries& series, const char* name, bool vector) {
        std::vector<hsize_t> want{shape[1]};
        if (vector) want.push_back(shape[2]);
        std::vector<hsize_t> got = hdf5::dataset_dims(series.value.get());
        if (got.empty() || std::vector<hsize_t>(got.begin() + 1, got.end()) != want)
            fail(std::string(name) + "/value does not match position/value in shape");
    };
    check_shape(velocity, "velocity", true);
    check_shape(temperature, "temperature", false);
    if (force) check_shape(*force, "force", true);
    if (image) check_shape(*image, "image", true);

    if (!hdf5::path_exists(file.get(), "particles/all/mass")) fail("no /particles/all/mass");
    Handle mass = hdf5::open_dataset(file.get(), "particles/all/mass");
    // Checked against its stored bytes, mass bounds the particle count that sizes every frame read.
    const std::vector<double> values =
        hdf5::read_doubles(mass.get(), static_cast<std::size_t>(particle_count), "mass (one value per particle)");
    masses = Eigen::Map<const Vector>(values.data(), static_cast<Eigen::Index>(values.size()));

    frames = std::min({complete_entries(position), complete_entries(velocity), complete_entries(temperature)});
    if (force) frames = std::min(frames, complete_entries(*force));
    if (image) frames = std::min(frames, complete_entries(*image));
    if (edges) frames = std::min(frames, complete_entries(*edges));
    Handle all = hdf5::open_group(file.get(), "particles/all");
    for (const std::string& name : hdf5::child_names(all.get())) {
        static const char* const own[] = {"box", "mass", "position", "image", "velocity", "temperature", "force"};
        if (std::find(std::begin(own), std::end(own), name) != std::end(own)) continue;
        if (!hdf5::path_exists(all.get(), name + "/value")) continue;
        OpenSeries series = open_series(all.get(), name);
        const std::vector<hsize_t> dims = hdf5::dataset_dims(series.value.get());
        if (dims.size() != 2 || static_cast<std::int64_t>(dims[1]) != particle_count)
            fail("particle field '" + name + "' must have shape [F][N]");
        frames = std::min(frames, complete_entries(series));
        scalars.emplace_back(name, std::move(series));
    }
}

H5mdReader::H5mdReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
    impl_->path = path;
    impl_->guarded([&] {
        impl_->open_file();
        impl_->read_structure();
        return 0;
    });
}

H5mdReader::H5mdReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

H5mdReader H5mdReader::from_image(const void* data, std::size_t size, const std::string& name) {
    auto impl = std::make_unique<Impl>();
    impl->path = name;
    impl->guarded([&] {
        impl->open_image(data, size);
        impl->read_structure();
        return 0;
    });
    return H5mdReader(std::move(impl));
}

H5mdReader::~H5mdReader() = default;
H5mdReader::H5mdReader(H5mdReader&&) noexcept = default;
H5mdReader& H5mdReader::operator=(H5mdReader&&) noexcept = default;

const std::string& H5mdReader::path() const { return impl_->path; }
int H5mdReader::dimension() const { return impl_->box.dim; }
std::int64_t H5mdReader::particle_count() const { return impl_->particle_count; }
const Box& H5mdReader::box() const { return impl_->box; }
const Vector& H5mdReader::masses() const { return impl_->masses; }
bool H5mdReader::has_forces() const { return impl_->force.has_value(); }
std::int64_t H5mdReader::frame_count() const { return static_cast<std::int64_t>(impl_->frames); }

std::vector<std::int64_t> H5mdReader::steps() const {
    return impl_->guarded([&] { return read_int64s(impl_->position.step.get(), impl_->frames); });
}

std::vector<double> H5mdReader::times() const {
    return impl_->guarded([&] { return read_scalar_entries(impl_->position.time.get(), 0, impl_->frames); });
}

H5mdFrame H5mdReader::read_frame(std::int64_t index) const {
    const auto frames = static_cast<std::int64_t>(impl_->frames);
    const std::int64_t k = index < 0 ? frames + index : index;
    if (k < 0 || k >= frames)
        impl_->fail("frame " + std::to_string(index) + " does not exist (the file has " + std::to_string(frames) +
                    " complete frames)");
    return impl_->guarded([&] {
        const auto first = static_cast<hsize_t>(k);
        const auto d = static_cast<Eigen::Index>(impl_->box.dim);
        const auto n = static_cast<Eigen::Index>(impl_->particle_count);
        H5mdFrame frame;
        frame.step = read_int64s(impl_->position.step.get(), first + 1).back();
        frame.time = read_scalar_entries(impl_->position.time.get(), first, 1).front();
        auto read_matrix = [&](const OpenSeries& series, Eigen::Index rows, const char* name) {
            const std::int64_t step = read_int64s(series.step.get(), first + 1).back();
            if (step != frame.step)
                throw Error(std::string(name) + " of frame " + std::to_string(k) + " is at step " +
                            std::to_string(step) + ", position at " + std::to_string(frame.step));
            Matrix values(rows, n);  // D x N column-major is exactly one [N][D] entry
            read_entries_into(series.value.get(), first, 1, values.data());
            return values;
        };
        frame.positions = read_matrix(impl_->position, d, "position");
        if (impl_->image) {  // stored wrapped into the box: unwrap = wrapped + image * edge
            const Matrix image = read_matrix(*impl_->image, d, "image");
            for (Eigen::Index axis = 0; axis < d; ++axis)
                frame.positions.row(axis) += image.row(axis) * impl_->box.length(static_cast<int>(axis));
        }
        frame.velocities = read_matrix(impl_->velocity, d, "velocity");
        frame.temperatures = read_matrix(impl_->temperature, 1, "temperature").transpose();
        if (impl_->force) frame.forces = read_matrix(*impl_->force, d, "force");
        return frame;
    });
}

std::vector<std::string> H5mdReader::particle_scalar_names() const {
    std::vector<std::string> names;
    for (const auto& named : impl_->scalars) names.push_back(named.first);
    return names;
}

Vector H5mdReader::read_particle_scalar(const std::string& name, std::int64_t index) const {
    const auto frames = static_cast<std::int64_t>(impl_->frames);
    const std::int64_t k = index < 0 ? frames + index : index;
    if (k < 0 || k >= frames)
        impl_->fail("frame " + std::to_string(index) + " does not exist (the file has " + std::to_string(frames) +
                    " complete frames)");
    const auto found = std::find_if(impl_->scalars.begin(), impl_->scalars.end(),
                                    [&](const auto& named) { return named.first == name; });
    if (found == impl_->scalars.end()) impl_->fail("no particle field '" + name + "'");
    return impl_->guarded([&] {
        Vector values(impl_->particle_count);
        read_entries_into(found->second.value.get(), static_cast<hsize_t>(k), 1, values.data());
        return values;
    });
}

std::vector<std::string> H5mdReader::observable_names() const {
    return impl_->guarded([&] {
        if (!hdf5::path_exists(impl_->file.get(), "observables")) return std::vector<std::string>{};
        Handle group = hdf5::open_group(impl_->file.get(), "observables");
        return hdf5::child_names(group.get());
    });
}

H5mdObservable H5mdReader::observable(const std::string& name) const {
    return impl_->guarded([&] {
        const OpenSeries series = open_series(impl_->file.get(), "observables/" + name);
        const hsize_t entries = complete_entries(series);
        H5mdObservable result;
        result.steps = read_int64s(series.step.get(), entries);
        result.times = read_scalar_entries(series.time.get(), 0, entries);
        result.values = read_scalar_entries(series.value.get(), 0, entries);
        return result;
    });
}

std::string H5mdReader::case_text() const {
    return impl_->guarded([&] {
        if (!hdf5::path_exists(impl_->file.get(), "parameters/case")) return std::string();
        Handle dataset = hdf5::open_dataset(impl_->file.get(), "parameters/case");
        return hdf5::read_string_dataset(dataset.get());
    });
}

SolverStatistics H5mdReader::solver_statistics() const {
    return impl_->guarded([&] {
        SolverStatistics statistics;
        if (!hdf5::path_exists(impl_->file.get(), "parameters/solver")) return statistics;
        Handle group = hdf5::open_group(impl_->file.get(), "parameters/solver");
        // By name, never by iterating the attribute table (libhdf5 1.10 crashes on a damaged one).
        std::vector<std::string> names;
        if (hdf5::has_attribute(group.get(), h5md_statistic_names_attribute))
            names = hdf5::read_string_attribute(group.get(), h5md_statistic_names_attribute);
        else
            for (const char* legacy : h5md_legacy_statistic_names)
                if (hdf5::has_attribute(group.get(), legacy)) names.emplace_back(legacy);
        for (const std::string& name : names) {
            if (hdf5::attribute_is_integer(group.get(), name))
                statistics[name] = hdf5::read_int64_attribute(group.get(), name);
            else
                statistics[name] = hdf5::read_double_attribute(group.get(), name);
        }
        return statistics;
    });
}

namespace {

/// Throws unless every entry of @p values is finite (and positive when @p positive).
void require_finite(const Eigen::Ref<const Matrix>& values, const std::string& where, const char* quantity,
                    bool positive = false) {
    for (Eigen::Index i = 0; i < values.cols(); ++i)
        for (Eigen::Index c = 0; c < values.rows(); ++c) {
            const double value = values(c, i);
            if (!std::isfinite(value) || (positive && value <= 0.0)) {
                std::ostringstream message;
                message << where << ": " << quantity;
                if (values.rows() > 1) message << " component " << c;
                message << " of particle " << i << " is " << value
                        << (positive ? " (must be finite and positive)" : " (must be finite)");
                throw Error(message.str());
            }
        }
}

}  // namespace

H5mdState read_state(const std::string& path, std::int64_t index) {
    const H5mdReader reader(path);
    H5mdState state;
    state.box = reader.box();
    state.masses = reader.masses();
    state.frame = reader.read_frame(index);
    const std::int64_t k = index < 0 ? reader.frame_count() + index : index;
    const std::string where = "H5MD file '" + path + "' frame " + std::to_string(k) + " (step " +
                              std::to_string(state.frame.step) + ")";
    if (!std::isfinite(state.frame.time)) throw Error(where + ": time is not finite");
    require_finite(state.frame.positions, where, "position");
    require_finite(state.frame.velocities, where, "velocity");
    require_finite(state.frame.temperatures.transpose(), where, "temperature");
    if (state.frame.forces) require_finite(*state.frame.forces, where, "force");
    require_finite(state.masses.transpose(), "H5MD file '" + path + "'", "mass", true);
    return state;
}

}  // namespace mesotherm
