#include "mesotherm/io/h5md_writer.hpp"
#include "mesotherm/version.hpp"

#include <pwd.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "io/h5md_names.hpp"
#include "io/hdf5_handle.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/io/xdmf.hpp"

namespace mesotherm {

namespace {

using hdf5::Handle;


/// One H5MD time-dependent element: step, time and value grown together by one entry per frame.
struct Series {
    Handle group;
    Handle step;
    Handle time;
    Handle value;
    std::vector<hsize_t> entry_shape;   // shape of one entry of value: {}, {N} or {N, D}
    hsize_t entries = 0;                // committed entries (steps written)
};

Handle chunked_dataset(hid_t group, const char* name, hid_t file_type, const std::vector<hsize_t>& entry_shape,
                       hsize_t entries_per_chunk, hid_t fill_type, const void* fill) {
    std::vector<hsize_t> dims{0}, max_dims{H5S_UNLIMITED}, chunk{entries_per_chunk};
    for (hsize_t extent : entry_shape) {
        dims.push_back(extent);
        max_dims.push_back(extent);
        chunk.push_back(std::max<hsize_t>(extent, 1));
    }
    Handle space = hdf5::checked_space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()),
                                       std::string("cannot create the space of '") + name + "'");
    Handle properties = hdf5::checked_plist(H5Pcreate(H5P_DATASET_CREATE), "cannot create dataset properties");
    hdf5::check(H5Pset_chunk(properties.get(), static_cast<int>(chunk.size()), chunk.data()), "cannot set chunking");
    hdf5::check(H5Pset_fill_value(properties.get(), fill_type, fill), "cannot set a fill value");
    hdf5::check(H5Pset_obj_track_times(properties.get(), false), "cannot switch off time tracking");
    return hdf5::checked_dataset(
        H5Dcreate2(group, name, file_type, space.get(), H5P_DEFAULT, properties.get(), H5P_DEFAULT),
        std::string("cannot create dataset '") + name + "'");
}

/// Writes the H5MD `unit` attribute of @p object (mesotherm's reduced units, docs/output.md).
void write_unit(hid_t object, const char* unit) {
    if (unit != nullptr) hdf5::write_attribute(object, "unit", std::string(unit));
}

Series create_series(hid_t parent, const std::string& name, const std::vector<hsize_t>& entry_shape,
                     const char* unit = nullptr, bool integer_values = false) {
    Series series;
    series.group = hdf5::create_group(parent, name);
    series.entry_shape = entry_shape;
    const std::int64_t step_fill = h5md_unwritten_step;
    const double value_fill = std::numeric_limits<double>::quiet_NaN();
    // step and time are tiny: many entries per chunk; value: one frame per chunk.
    series.step = chunked_dataset(series.group.get(), "step", H5T_STD_I64LE, {}, 256, H5T_NATIVE_INT64, &step_fill);
    series.time = chunked_dataset(series.group.get(), "time", H5T_IEEE_F64LE, {}, 256, H5T_NATIVE_DOUBLE, &value_fill);
    const hsize_t value_chunk = entry_shape.empty() ? 256 : 1;
    const std::int32_t integer_fill = 0;
    series.value = integer_values
                       ? chunked_dataset(series.group.get(), "value", H5T_STD_I32LE, entry_shape, value_chunk,
                                         H5T_NATIVE_INT32, &integer_fill)
                       : chunked_dataset(series.group.get(), "value", H5T_IEEE_F64LE, entry_shape, value_chunk,
                                         H5T_NATIVE_DOUBLE, &value_fill);
    write_unit(series.time.get(), "tau");
    write_unit(series.value.get(), unit);
    return series;
}

/// Grows @p dataset to @p entries entries along its first axis and writes entry
/// entries - 1 from @p data (memory type @p memory_type, shape @p entry_shape).
void write_entry(hid_t dataset, hsize_t entries, const std::vector<hsize_t>& entry_shape, hid_t memory_type,
                 const void* data) {
    std::vector<hsize_t> dims{entries}, start{entries - 1}, count{1};
    for (hsize_t extent : entry_shape) {
        dims.push_back(extent);
        start.push_back(0);
        count.push_back(extent);
    }
    hdf5::check(H5Dset_extent(dataset, dims.data()), "cannot extend a time series");
    Handle file_space = hdf5::checked_space(H5Dget_space(dataset), "cannot get a dataset's space");
    hdf5::check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
                "cannot select a frame");
    Handle memory_space = hdf5::checked_space(
        H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), "cannot create a memory space");
    hdf5::check(H5Dwrite(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, data),
                "cannot write a frame");
}

/// Phase one of an append: the entry's value and time (invisible to readers until its step).
void write_value_and_time(Series& series, double time, const double* value) {
    write_entry(series.value.get(), series.entries + 1, series.entry_shape, H5T_NATIVE_DOUBLE, value);
    write_entry(series.time.get(), series.entries + 1, {}, H5T_NATIVE_DOUBLE, &time);
}

void write_value_and_time(Series& series, double time, const std::int32_t* value) {
    write_entry(series.value.get(), series.entries + 1, series.entry_shape, H5T_NATIVE_INT32, value);
    write_entry(series.time.get(), series.entries + 1, {}, H5T_NATIVE_DOUBLE, &time);
}

/// Phase two: the step, which commits the entry.
void commit_step(Series& series, std::int64_t step) {
    write_entry(series.step.get(), series.entries + 1, {}, H5T_NATIVE_INT64, &step);
    ++series.entries;
}

/// The dense storage of @p values: its own when densely stored, else @p copy filled with it
/// (an Eigen::Ref may be a strided view such as a block of rows).
const double* dense_data(const ConstMatrixRef& values, Matrix& copy) {
    if (values.outerStride() == values.rows()) return values.data();
    copy = values;
    return copy.data();
}

/// Positions on periodic axes folded into [lo, hi), with the H5MD image (box lengths
/// subtracted per axis) so that unwrapped = wrapped + image * edge.
void wrap_into_box(const Box& box, Matrix& x, std::vector<std::int32_t>& image) {
    image.assign(static_cast<std::size_t>(x.size()), 0);
    for (Eigen::Index i = 0; i < x.cols(); ++i)
        for (int axis = 0; axis < box.dim; ++axis) {
            if (box.boundary[axis] != Boundary::Periodic) continue;
            const double edge = box.length(axis);
            double shift = std::floor((x(axis, i) - box.lo[axis]) / edge);
            if (shift == 0.0) continue;
            double wrapped = x(axis, i) - shift * edge;
            if (wrapped >= box.lo[axis] + edge) {  // rounding landed on the upper face: one more edge
                wrapped -= edge;
                shift += 1.0;
            }
            x(axis, i) = wrapped;
            image[static_cast<std::size_t>(i * box.dim + axis)] = static_cast<std::int32_t>(shift);
        }
}

bool any_periodic(const Box& box) {
    for (int axis = 0; axis < box.dim; ++axis)
        if (box.boundary[axis] == Boundary::Periodic) return true;
    return false;
}

bool ends_with(const std::string& name, const std::string& suffix) {
    return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// The unit of an observable mesotherm writes, from its name: energies and the groups' work and
/// heat in V0, the groups' `<group>.<quantity>` in theirs; other names get no unit.
const char* observable_unit(const std::string& name) {
    if (ends_with(name, "_energy") || name == "reservoir_heat" || name == "prescribed_work" ||
        name == "external_work" || ends_with(name, ".work") || ends_with(name, ".heat"))
        return "V0";
    for (const char* axis : {"_x", "_y", "_z"}) {
        if (ends_with(name, std::string(".force") + axis)) return "V0 r0-1";
        if (ends_with(name, std::string(".mean_velocity") + axis)) return "r0 tau-1";
    }
    return ends_with(name, ".mean_temperature") ? "theta" : nullptr;
}

std::string file_stem_name(const std::string& path) {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

std::string default_author() {
    if (const char* user = std::getenv("USER"); user != nullptr && *user != '\0') return user;
    if (const passwd* entry = ::getpwuid(::geteuid()); entry != nullptr && entry->pw_name != nullptr)
        return entry->pw_name;
    return "unknown";
}

struct H5mdWriter::Impl {
    std::string path;
    H5mdWriterOptions options;
    Box box;
    std::int64_t particle_count = 0;
    Handle file;
    Handle particles;        // /particles/all
    Handle observables;      // /observables
    Handle parameters;       // /parameters
    Series edges;            // /particles/all/box/edges, one entry per frame
    Matrix edge_matrix;      // its (fixed) value: diag(box lengths)
    Series position, velocity, temperature;
    std::optional<Series> image;  // present when an axis is periodic
    std::optional<Series> force;
    std::vector<std::pair<std::string, Series>> scalar_series;  // per-particle fields, in frame order
    std::map<std::string, Series> observable_series;
    std::vector<double> frame_times;
    std::optional<std::int64_t> last_step;
    std::size_t frames_in_sidecar = 0;

    [[noreturn]] void fail(const std::string& what) const {
        throw Error("H5MD file '" + path + "': " + what);
    }

    template <class Action>
    void guarded(Action action) {
        hdf5::QuietErrors quiet;
        if (!file.valid()) fail("already closed");
        try {
            action();
        } catch (const Error& error) {
            fail(error.what());
        }
    }

    void create_file();
    void write_fixed_parts(const Vector& masses);
    void flush_file();
    void update_sidecar(bool force_rewrite);

    /// Per-particle fields of a frame: valid names and sizes, the same names as the first frame's.
    void check_scalars(const std::vector<ParticleScalarField>& scalars, bool first_frame) const {
        static const char* const reserved[] = {"box", "mass", "position", "image", "velocity", "temperature", "force"};
        for (std::size_t k = 0; k < scalars.size(); ++k) {
            const std::string& name = scalars[k].name;
            if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
                fail("particle field name '" + name + "' is empty or contains '/'");
            for (const char* own : reserved)
                if (name == own) fail("particle field name '" + name + "' is one of mesotherm's own elements");
            for (std::size_t j = 0; j < k; ++j)
                if (scalars[j].name == name) fail("particle field '" + name + "' is given twice");
            if (scalars[k].values.size() != particle_count)
                fail("particle field '" + name + "' has " + std::to_string(scalars[k].values.size()) +
                     " values, expected " + std::to_string(particle_count));
        }
        if (first_frame) return;
        bool same = scalars.size() == scalar_series.size();
        for (std::size_t k = 0; same && k < scalars.size(); ++k) same = scalars[k].name == scalar_series[k].first;
        if (!same) fail("a frame's particle fields must be those of the first frame, in the same order");
    }
    void write_case(const std::string& text);
};

void H5mdWriter::Impl::create_file() {
    Handle access = hdf5::checked_plist(H5Pcreate(H5P_FILE_ACCESS), "cannot create file access properties");
    // No lock: a monitor may read the file during the run (see the header comment).
    hdf5::check(H5Pset_file_locking(access.get(), false, true), "cannot switch off file locking");
    const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get());
    if (id < 0) {
        const std::string cause = hdf5::last_error_description();
        fail("cannot create the file" + (cause.empty() ? std::string() : ": " + cause));
    }
    file = Handle(id, H5Fclose);
}

void H5mdWriter::Impl::write_fixed_parts(const Vector& masses) {
    const int dim = box.dim;
    Handle h5md = hdf5::create_group(file.get(), "h5md");
    hdf5::write_attribute(h5md.get(), "version", std::vector<int>{1, 1});
    Handle author = hdf5::create_group(h5md.get(), "author");
    hdf5::write_attribute(author.get(), "name", options.author.empty() ? default_author() : options.author);
    Handle creator = hdf5::create_group(h5md.get(), "creator");
    hdf5::write_attribute(creator.get(), "name", std::string("mesotherm"));
    hdf5::write_attribute(creator.get(), "version", version());

    Handle particles_root = hdf5::create_group(file.get(), "particles");
    particles = hdf5::create_group(particles_root.get(), "all");
    Handle box_group = hdf5::create_group(particles.get(), "box");
    hdf5::write_attribute(box_group.get(), "dimension", std::int64_t{dim});  // H5MD: a scalar
    std::vector<std::string> boundary;
    std::vector<double> lower, upper;
    for (int axis = 0; axis < dim; ++axis) {
        boundary.push_back(name_of(h5md_boundary_names, box.boundary[axis]));
        lower.push_back(box.lo[axis]);
        upper.push_back(box.hi[axis]);
    }
    hdf5::write_attribute(box_group.get(), "boundary", boundary);
    // The fixed corners (mesotherm extensions): the exact box, there before the first frame.
    const std::vector<hsize_t> axis_dims{static_cast<hsize_t>(dim)};
    hdf5::write_double_dataset(box_group.get(), "lower_corner", axis_dims, lower.data());
    hdf5::write_double_dataset(box_group.get(), "upper_corner", axis_dims, upper.data());
    hdf5::write_double_dataset(particles.get(), "mass", {static_cast<hsize_t>(particle_count)}, masses.data());
    for (const char* name : {"box/lower_corner", "box/upper_corner"}) {
        Handle dataset = hdf5::checked_dataset(H5Dopen2(particles.get(), name, H5P_DEFAULT),
                                               std::string("cannot open '") + name + "'");
        write_unit(dataset.get(), "r0");
    }
    // The edges as a time-dependent D x D matrix (rows: the edge vectors), one entry per frame:
    // the form MDAnalysis reads (docs/output.md); the box itself never changes.
    edges = create_series(box_group.get(), "edges", {static_cast<hsize_t>(dim), static_cast<hsize_t>(dim)}, "r0");
    edge_matrix = Matrix::Zero(dim, dim);
    for (int axis = 0; axis < dim; ++axis) edge_matrix(axis, axis) = box.length(axis);
    {
        Handle dataset = hdf5::checked_dataset(H5Dopen2(particles.get(), "mass", H5P_DEFAULT), "cannot open 'mass'");
        write_unit(dataset.get(), "m0");
    }

    const auto n = static_cast<hsize_t>(particle_count);
    const auto d = static_cast<hsize_t>(dim);
    position = create_series(particles.get(), "position", {n, d}, "r0");
    if (any_periodic(box)) image = create_series(particles.get(), "image", {n, d}, nullptr, true);
    velocity = create_series(particles.get(), "velocity", {n, d}, "r0 tau-1");
    temperature = create_series(particles.get(), "temperature", {n}, "theta");
    observables = hdf5::create_group(file.get(), "observables");
    parameters = hdf5::create_group(file.get(), "parameters");
    Handle solver = hdf5::create_group(parameters.get(), "solver");
    if (!options.case_text.empty()) write_case(options.case_text);
}

void H5mdWriter::Impl::flush_file() {
    hdf5::check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "cannot flush");
}

void H5mdWriter::Impl::write_case(const std::string& text) {
    if (H5Lexists(parameters.get(), "case", H5P_DEFAULT) > 0)
        hdf5::check(H5Ldelete(parameters.get(), "case", H5P_DEFAULT), "cannot replace /parameters/case");
    hdf5::write_string_dataset(parameters.get(), "case", text);
}

void H5mdWriter::Impl::update_sidecar(bool force_rewrite) {
    if (!options.write_xdmf) return;
    const std::size_t frames = frame_times.size();
    // Rewriting costs O(frames), so after the first frames the sidecar is refreshed only once
    // it lags by a sixteenth: O(1) amortised per frame, and close() brings it up to date.
    const std::size_t lag = frames - frames_in_sidecar;
    if (!force_rewrite && lag < std::max<std::size_t>(1, frames / 16)) return;
    if (force_rewrite && lag == 0 && frames_in_sidecar > 0) return;
    XdmfLayout layout;
    layout.h5_file_name = file_stem_name(path);
    layout.dimension = box.dim;
    layout.particle_count = particle_count;
    layout.times = frame_times;
    layout.has_forces = force.has_value();
    for (const auto& named : scalar_series) layout.particle_scalars.push_back(named.first);
    std::sort(layout.particle_scalars.begin(), layout.particle_scalars.end());  // as write_xdmf_for lists them
    write_xdmf(xdmf_path_for(path), layout);
    frames_in_sidecar = frames;
}

H5mdWriter::H5mdWriter(const std::string& path, const Box& box, const Vector& masses,
                       const H5mdWriterOptions& options)
    : impl_(std::make_unique<Impl>()) {
    Impl& impl = *impl_;
    impl.path = path;
    impl.options = options;
    impl.box = box;
    impl.particle_count = masses.size();
    hdf5::QuietErrors quiet;
    try {
        box.validate();
        hdf5::require_free_space(path, 8 * static_cast<std::uint64_t>(masses.size()) + options.case_text.size());
    } catch (const Error& error) {
        impl.fail(error.what());
    }
    impl.create_file();
    impl.guarded([&] {
        impl.write_fixed_parts(masses);
        impl.flush_file();
    });
}

H5mdWriter::~H5mdWriter() {
    if (!impl_) return;
    try {
        close();
    } catch (...) {
        // A destructor must not throw; close() explicitly to see the error.
    }
}

H5mdWriter::H5mdWriter(H5mdWriter&&) noexcept = default;
H5mdWriter& H5mdWriter::operator=(H5mdWriter&&) noexcept = default;

void H5mdWriter::append_frame(std::int64_t step, double time, const ConstMatrixRef& x, const ConstMatrixRef& v,
                              const ConstVectorRef& T, const Matrix* forces,
                              const std::vector<ParticleScalarField>* scalars) {
    Impl& impl = *impl_;
    const auto d = static_cast<Eigen::Index>(impl.box.dim);
    const auto n = static_cast<Eigen::Index>(impl.particle_count);
    auto require_shape = [&](const char* what, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows) {
        if (rows != want_rows || cols != n)
            impl.fail(std::string(what) + " has shape " + std::to_string(rows) + " x " + std::to_string(cols) +
                      ", expected " + std::to_string(want_rows) + " x " + std::to_string(n));
    };
    require_shape("positions", x.rows(), x.cols(), d);
    require_shape("velocities", v.rows(), v.cols(), d);
    if (T.size() != n)
        impl.fail("temperatures have " + std::to_string(T.size()) + " entries, expected " + std::to_string(n));
    if (forces != nullptr) require_shape("forces", forces->rows(), forces->cols(), d);
    if (!std::isfinite(time)) impl.fail("frame time " + std::to_string(time) + " is not finite");
    if (impl.last_step && step <= *impl.last_step)
        impl.fail("step " + std::to_string(step) + " does not follow step " + std::to_string(*impl.last_step));
    const bool first_frame = impl.frame_times.empty();
    if (!first_frame && (forces != nullptr) != impl.force.has_value())
        impl.fail(impl.force ? "this file stores forces, but the frame has none"
                             : "forces were not stored from the first frame, so they cannot be added later");

    const std::vector<ParticleScalarField> no_scalars;
    const std::vector<ParticleScalarField>& extra = scalars != nullptr ? *scalars : no_scalars;
    impl.check_scalars(extra, first_frame);

    impl.guarded([&] {
        hdf5::require_free_space(impl.path,
                                 8 * static_cast<std::uint64_t>(n) * (d * (forces ? 3 : 2) + 1 + extra.size()));
        if (first_frame && forces != nullptr)
            impl.force = create_series(impl.particles.get(), "force",
                                       {static_cast<hsize_t>(n), static_cast<hsize_t>(d)}, "V0 r0-1");
        if (first_frame)
            for (const ParticleScalarField& field : extra)
                impl.scalar_series.emplace_back(
                    field.name, create_series(impl.particles.get(), field.name, {static_cast<hsize_t>(n)},
                                              field.unit.empty() ? nullptr : field.unit.c_str()));
        // D x N column-major is exactly the [N][D] row-major layout of one H5MD entry.
        Matrix x_copy = x, v_copy;
        std::vector<std::int32_t> image;
        if (impl.image) wrap_into_box(impl.box, x_copy, image);
        write_value_and_time(impl.edges, time, impl.edge_matrix.data());
        write_value_and_time(impl.position, time, x_copy.data());
        if (impl.image) write_value_and_time(*impl.image, time, image.data());
        write_value_and_time(impl.velocity, time, dense_data(v, v_copy));
        write_value_and_time(impl.temperature, time, T.data());  // a vector Ref is always dense
        if (impl.force) write_value_and_time(*impl.force, time, forces->data());
        for (std::size_t k = 0; k < extra.size(); ++k)
            write_value_and_time(impl.scalar_series[k].second, time, extra[k].values.data());
        impl.flush_file();
        for (auto& named : impl.scalar_series) commit_step(named.second, step);
        commit_step(impl.edges, step);
        commit_step(impl.position, step);
        if (impl.image) commit_step(*impl.image, step);
        commit_step(impl.velocity, step);
        commit_step(impl.temperature, step);
        if (impl.force) commit_step(*impl.force, step);
        impl.flush_file();
        impl.frame_times.push_back(time);
        impl.last_step = step;
        impl.update_sidecar(false);
    });
}

void H5mdWriter::append_observables(std::int64_t step, double time, const std::map<std::string, double>& values) {
    Impl& impl = *impl_;
    for (const auto& [name, value] : values) {
        (void)value;
        if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
            impl.fail("observable name '" + name + "' is empty or contains '/'");
    }
    impl.guarded([&] {
        hdf5::require_free_space(impl.path, 64 * values.size());
        for (const auto& [name, value] : values) {
            auto found = impl.observable_series.find(name);
            if (found == impl.observable_series.end())
                found = impl.observable_series
                            .emplace(name, create_series(impl.observables.get(), name, {}, observable_unit(name)))
                            .first;
            write_value_and_time(found->second, time, &value);
        }
        impl.flush_file();
        for (const auto& entry : values) commit_step(impl.observable_series.at(entry.first), step);
        impl.flush_file();
    });
}

void H5mdWriter::write_parameters(const std::string& case_text, const SolverStatistics& statistics) {
    Impl& impl = *impl_;
    impl.guarded([&] {
        hdf5::require_free_space(impl.path, case_text.size() + 64 * statistics.size());
        impl.write_case(case_text);
        Handle solver = hdf5::open_group(impl.parameters.get(), "solver");
        for (const std::string& old : hdf5::attribute_names(solver.get()))
            hdf5::check(H5Adelete(solver.get(), old.c_str()), "cannot remove solver statistic '" + old + "'");
        std::vector<std::string> names;
        for (const auto& entry : statistics) names.push_back(entry.first);
        if (!names.empty()) hdf5::write_attribute(solver.get(), h5md_statistic_names_attribute, names);
        for (const auto& [name, value] : statistics) {
            require(name != h5md_statistic_names_attribute,
                    std::string("a solver statistic cannot be called '") + h5md_statistic_names_attribute + "'");
            if (const auto* count = std::get_if<std::int64_t>(&value))
                hdf5::write_attribute(solver.get(), name, *count);
            else
                hdf5::write_attribute(solver.get(), name, std::get<double>(value));
        }
        impl.flush_file();
    });
}

void H5mdWriter::flush() {
    impl_->guarded([&] { impl_->flush_file(); });
}

void H5mdWriter::close() {
    Impl& impl = *impl_;
    if (!impl.file.valid()) return;
    hdf5::QuietErrors quiet;
    std::string failure;
    try {
        impl.update_sidecar(true);
    } catch (const Error& error) {
        failure = error.what();
    }
    // Close every object before the file so H5Fclose really releases it.
    impl.force.reset();
    impl.image.reset();
    impl.scalar_series.clear();
    impl.observable_series.clear();
    impl.edges = Series{};
    impl.position = Series{};
    impl.velocity = Series{};
    impl.temperature = Series{};
    impl.particles.reset();
    impl.observables.reset();
    impl.parameters.reset();
    if (!impl.file.reset() && failure.empty()) failure = "cannot close: " + hdf5::last_error_description();
    if (!failure.empty()) impl.fail(failure);
}

const std::string& H5mdWriter::path() const { return impl_->path; }

std::string H5mdWriter::xdmf_path() const { return xdmf_path_for(impl_->path); }

std::int64_t H5mdWriter::frame_count() const { return static_cast<std::int64_t>(impl_->frame_times.size()); }

}  // namespace mesotherm
