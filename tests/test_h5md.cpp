// H5MD output: exact round trips, the H5MD 1.1 layout checked with the raw HDF5 C API, the
// XDMF sidecar, the reader's robustness to partially written frames, and error messages.

#include <gtest/gtest.h>
// The library links HDF5 privately, so the tests may not see its include directory.
#if __has_include(<hdf5.h>)
#include <hdf5.h>
#else
#include <hdf5/serial/hdf5.h>
#endif
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <limits>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "mesotherm/error.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/io/h5md_writer.hpp"
#include "mesotherm/io/xdmf.hpp"

#if defined(__SANITIZE_ADDRESS__)
// The damaged-file test below makes libhdf5 1.10 leak inside itself, as the fuzzer found: this
// program gets the fuzz target's two narrow suppressions (fuzz/lsan-hdf5.supp, with the
// evidence) and the slow unwinder that sees libhdf5's frames. Any other leak still fails.
extern "C" const char* __asan_default_options() { return "fast_unwind_on_malloc=0:malloc_context_size=16"; }
extern "C" const char* __lsan_default_suppressions() { return "leak:H5O_protect\nleak:H5D__layout_oh_read\n"; }
#endif

namespace mesotherm {
namespace {

namespace fs = std::filesystem;

/// A fresh directory per test, removed afterwards.
class H5mdTest : public ::testing::Test {
protected:
    void SetUp() override {
        std::string pattern = (fs::temp_directory_path() / "mesotherm-h5md-XXXXXX").string();
        ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
        dir_ = pattern;
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string file(const std::string& name) const { return (dir_ / name).string(); }

    fs::path dir_;
};

Box make_box(int dim) {
    Box box;
    box.dim = dim;
    box.lo = Vec3(-1.5, 0.25, 2.0);
    box.hi = Vec3(4.5, 7.0, 9.5);
    box.boundary = {Boundary::Periodic, Boundary::Free, Boundary::Periodic};
    return box;
}

Matrix random_matrix(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> uniform(-3.0, 3.0);
    Matrix m(rows, cols);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = uniform(rng);
    return m;
}

struct Trajectory {
    std::vector<Matrix> x, v, f;
    std::vector<Vector> T;
    std::vector<std::int64_t> steps;
    std::vector<double> times;
};

Trajectory random_trajectory(int dim, int n, int frames, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    Trajectory t;
    for (int k = 0; k < frames; ++k) {
        t.x.push_back(random_matrix(dim, n, rng));
        t.v.push_back(random_matrix(dim, n, rng));
        t.f.push_back(random_matrix(dim, n, rng));
        t.T.push_back(random_matrix(n, 1, rng).array().abs());
        t.steps.push_back(7 + 13 * k);
        t.times.push_back(0.1 + 0.37 * k);
    }
    return t;
}

Vector masses_for(int n) {
    Vector masses(n);
    for (int i = 0; i < n; ++i) masses[i] = 1.0 + 0.5 * i;
    return masses;
}

void write_trajectory(const std::string& path, const Box& box, const Trajectory& t, bool forces,
                      const H5mdWriterOptions& options = {}) {
    H5mdWriter writer(path, box, masses_for(static_cast<int>(t.x.front().cols())), options);
    for (std::size_t k = 0; k < t.x.size(); ++k) {
        writer.append_frame(t.steps[k], t.times[k], t.x[k], t.v[k], t.T[k], forces ? &t.f[k] : nullptr);
        writer.append_observables(t.steps[k], t.times[k],
                                  {{"kinetic_energy", 1.0 + k}, {"total_energy", -2.5 * k}});
    }
    writer.close();
}

bool same(const Matrix& a, const Matrix& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() && (a.array() == b.array()).all();
}

/// Positions read back: stored wrapped into the box on periodic axes and unwrapped by the
/// reader (wrapped + image * edge), so equal to the written ones up to rounding of that sum.
bool same_positions(const Matrix& read, const Matrix& written) {
    if (read.rows() != written.rows() || read.cols() != written.cols()) return false;
    const double scale = std::max(1.0, written.cwiseAbs().maxCoeff());
    return ((read - written).cwiseAbs().array() <= 8 * std::numeric_limits<double>::epsilon() * scale).all();
}

std::string message_of(const std::function<void()>& action) {
    try {
        action();
    } catch (const Error& error) {
        return error.what();
    }
    return "(no error)";
}

// ---- raw HDF5 helpers for checking the layout independently of the reader ----

std::vector<hsize_t> dims_of(hid_t file, const std::string& path) {
    const hid_t dataset = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
    EXPECT_GE(dataset, 0) << path;
    const hid_t space = H5Dget_space(dataset);
    std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    H5Sclose(space);
    H5Dclose(dataset);
    return dims;
}

std::vector<hsize_t> max_dims_of(hid_t file, const std::string& path) {
    const hid_t dataset = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(dataset);
    std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
    std::vector<hsize_t> max_dims(dims.size());
    H5Sget_simple_extent_dims(space, dims.data(), max_dims.data());
    H5Sclose(space);
    H5Dclose(dataset);
    return max_dims;
}

std::vector<hsize_t> chunk_of(hid_t file, const std::string& path) {
    const hid_t dataset = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
    const hid_t properties = H5Dget_create_plist(dataset);
    std::vector<hsize_t> chunk(8, 0);
    if (H5Pget_layout(properties) == H5D_CHUNKED) chunk.resize(static_cast<std::size_t>(H5Pget_chunk(properties, 8, chunk.data())));
    else chunk.clear();
    H5Pclose(properties);
    H5Dclose(dataset);
    return chunk;
}

/// Class and size in bytes of a dataset's element type.
std::pair<H5T_class_t, std::size_t> type_of(hid_t file, const std::string& path) {
    const hid_t dataset = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
    const hid_t type = H5Dget_type(dataset);
    const auto result = std::make_pair(H5Tget_class(type), H5Tget_size(type));
    H5Tclose(type);
    H5Dclose(dataset);
    return result;
}

std::vector<int> int_attribute(hid_t file, const std::string& object, const std::string& name) {
    const hid_t attribute = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(attribute, 0) << object << " @" << name;
    const hid_t type = H5Aget_type(attribute);
    EXPECT_EQ(H5Tget_class(type), H5T_INTEGER) << object << " @" << name;
    H5Tclose(type);
    const hid_t space = H5Aget_space(attribute);
    std::vector<int> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    H5Aread(attribute, H5T_NATIVE_INT, values.data());
    H5Sclose(space);
    H5Aclose(attribute);
    return values;
}

/// Fixed-length string attribute (scalar or array), as the writer stores them.
std::vector<std::string> string_attribute(hid_t file, const std::string& object, const std::string& name) {
    const hid_t attribute = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(attribute, 0) << object << " @" << name;
    const hid_t type = H5Aget_type(attribute);
    EXPECT_EQ(H5Tget_class(type), H5T_STRING);
    EXPECT_LE(H5Tis_variable_str(type), 0);
    const std::size_t width = H5Tget_size(type);
    const hid_t space = H5Aget_space(attribute);
    const auto count = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
    std::vector<char> buffer(width * count + 1, '\0');
    H5Aread(attribute, type, buffer.data());
    std::vector<std::string> values;
    for (std::size_t i = 0; i < count; ++i) values.emplace_back(buffer.data() + i * width, strnlen(buffer.data() + i * width, width));
    H5Sclose(space);
    H5Tclose(type);
    H5Aclose(attribute);
    return values;
}

bool exists(hid_t file, const std::string& path) {
    std::string prefix;
    std::stringstream parts(path);
    std::string part;
    while (std::getline(parts, part, '/')) {
        if (part.empty()) continue;
        prefix += "/" + part;
        if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    return true;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
}

// ---------------------------------------------------------------------------------------

TEST_F(H5mdTest, FramesObservablesAndParametersReadBackExactly) {
    for (int dim : {2, 3}) {
        for (bool forces : {false, true}) {
            const std::string path = file("run" + std::to_string(dim) + (forces ? "f" : "") + ".h5");
            const int n = 11, frames = 5;
            const Trajectory t = random_trajectory(dim, n, frames, 42 + dim);
            H5mdWriterOptions options;
            options.author = "Tester";
            options.case_text = "[system]\ndimension = " + std::to_string(dim) + "\n";
            write_trajectory(path, make_box(dim), t, forces, options);

            const H5mdReader reader(path);
            EXPECT_EQ(reader.dimension(), dim);
            EXPECT_EQ(reader.particle_count(), n);
            EXPECT_EQ(reader.frame_count(), frames);
            EXPECT_EQ(reader.has_forces(), forces);
            EXPECT_EQ(reader.steps(), t.steps);
            EXPECT_EQ(reader.times(), t.times);
            EXPECT_TRUE(same(reader.masses(), masses_for(n)));
            const Box box = reader.box(), want = make_box(dim);
            for (int axis = 0; axis < dim; ++axis) {
                EXPECT_EQ(box.lo[axis], want.lo[axis]);
                EXPECT_DOUBLE_EQ(box.hi[axis], want.hi[axis]);
                EXPECT_EQ(box.boundary[axis], want.boundary[axis]);
            }
            for (int k = 0; k < frames; ++k) {
                const H5mdFrame frame = reader.read_frame(k);
                EXPECT_EQ(frame.step, t.steps[k]);
                EXPECT_EQ(frame.time, t.times[k]);
                EXPECT_TRUE(same_positions(frame.positions, t.x[k])) << "frame " << k;
                EXPECT_TRUE(same(frame.velocities, t.v[k])) << "frame " << k;
                EXPECT_TRUE(same(frame.temperatures, t.T[k])) << "frame " << k;
                ASSERT_EQ(frame.forces.has_value(), forces);
                if (forces) {
                    EXPECT_TRUE(same(*frame.forces, t.f[k]));
                }
            }
            EXPECT_TRUE(same_positions(reader.read_frame(-1).positions, t.x.back()));
            EXPECT_EQ(reader.observable_names(), (std::vector<std::string>{"kinetic_energy", "total_energy"}));
            const H5mdObservable kinetic = reader.observable("kinetic_energy");
            EXPECT_EQ(kinetic.steps, t.steps);
            EXPECT_EQ(kinetic.times, t.times);
            EXPECT_EQ(kinetic.values, (std::vector<double>{1, 2, 3, 4, 5}));
            EXPECT_EQ(reader.case_text(), options.case_text);
        }
    }
}

TEST_F(H5mdTest, LayoutFollowsH5md11) {
    const std::string path = file("layout.h5");
    const int dim = 3, n = 7, frames = 4;
    H5mdWriterOptions options;
    options.author = "Ada";
    write_trajectory(path, make_box(dim), random_trajectory(dim, n, frames, 1), true, options);

    const hid_t file_id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(file_id, 0);
    EXPECT_EQ(int_attribute(file_id, "/h5md", "version"), (std::vector<int>{1, 1}));
    EXPECT_EQ(string_attribute(file_id, "/h5md/author", "name"), (std::vector<std::string>{"Ada"}));
    EXPECT_EQ(string_attribute(file_id, "/h5md/creator", "name"), (std::vector<std::string>{"mesotherm"}));
    EXPECT_FALSE(string_attribute(file_id, "/h5md/creator", "version").front().empty());

    EXPECT_EQ(int_attribute(file_id, "/particles/all/box", "dimension"), (std::vector<int>{dim}));
    EXPECT_EQ(string_attribute(file_id, "/particles/all/box", "boundary"),
              (std::vector<std::string>{"periodic", "none", "periodic"}));
    EXPECT_EQ(dims_of(file_id, "/particles/all/box/edges/value"), (std::vector<hsize_t>{frames, dim, dim}));
    EXPECT_EQ(dims_of(file_id, "/particles/all/box/edges/step"), (std::vector<hsize_t>{frames}));
    EXPECT_EQ(dims_of(file_id, "/particles/all/box/lower_corner"), (std::vector<hsize_t>{dim}));
    EXPECT_EQ(dims_of(file_id, "/particles/all/box/upper_corner"), (std::vector<hsize_t>{dim}));
    EXPECT_EQ(dims_of(file_id, "/particles/all/mass"), (std::vector<hsize_t>{n}));

    for (const char* name : {"position", "velocity", "force"}) {
        const std::string group = std::string("/particles/all/") + name;
        EXPECT_EQ(dims_of(file_id, group + "/value"), (std::vector<hsize_t>{frames, n, dim})) << name;
        EXPECT_EQ(max_dims_of(file_id, group + "/value").front(), H5S_UNLIMITED) << name;
        EXPECT_EQ(chunk_of(file_id, group + "/value"), (std::vector<hsize_t>{1, n, dim})) << name;
        EXPECT_EQ(dims_of(file_id, group + "/step"), (std::vector<hsize_t>{frames})) << name;
        EXPECT_EQ(dims_of(file_id, group + "/time"), (std::vector<hsize_t>{frames})) << name;
        EXPECT_EQ(type_of(file_id, group + "/step"), std::make_pair(H5T_INTEGER, std::size_t{8}));
        EXPECT_EQ(type_of(file_id, group + "/time"), std::make_pair(H5T_FLOAT, std::size_t{8}));
        EXPECT_EQ(type_of(file_id, group + "/value"), std::make_pair(H5T_FLOAT, std::size_t{8}));
    }
    EXPECT_EQ(dims_of(file_id, "/particles/all/temperature/value"), (std::vector<hsize_t>{frames, n}));
    EXPECT_EQ(dims_of(file_id, "/observables/kinetic_energy/value"), (std::vector<hsize_t>{frames}));
    EXPECT_EQ(dims_of(file_id, "/observables/kinetic_energy/step"), (std::vector<hsize_t>{frames}));
    EXPECT_TRUE(exists(file_id, "/parameters/solver"));
    H5Fclose(file_id);
}

TEST_F(H5mdTest, ParametersAreRewritable) {
    const std::string path = file("parameters.h5");
    {
        H5mdWriter writer(path, make_box(2), masses_for(3));
        writer.write_parameters("first = 1\n", {{"steps", std::int64_t{10}}, {"old", 1.0}});
        writer.write_parameters("second = 2\n", {{"steps", std::int64_t{12345678901}}, {"wall_seconds", 2.5}});
    }
    const H5mdReader reader(path);
    EXPECT_EQ(reader.case_text(), "second = 2\n");
    const SolverStatistics statistics = reader.solver_statistics();
    EXPECT_EQ(statistics.size(), 2u);
    EXPECT_EQ(std::get<std::int64_t>(statistics.at("steps")), 12345678901);
    EXPECT_EQ(std::get<double>(statistics.at("wall_seconds")), 2.5);
    EXPECT_EQ(reader.frame_count(), 0);
}

TEST_F(H5mdTest, StatisticsAreReadByTheirListedNamesAndEarlierFilesByTheKnownOnes) {
    // The reader never iterates an attribute table (libhdf5 1.10 crashed in H5Aiterate2 on a
    // damaged one, fuzz_h5md_reader): new files list their statistics in `names`.
    const std::string path = file("statistics.h5");
    {
        H5mdWriter writer(path, make_box(2), masses_for(3));
        writer.write_parameters("a = 1\n", {{"steps", std::int64_t{7}}, {"my_counter", 2.5}});
    }
    EXPECT_EQ(H5mdReader(path).solver_statistics().size(), 2u);
    // A file of an earlier version has no `names`: its statistics are the ones mesotherm wrote then.
    hid_t file_id = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file_id, 0);
    ASSERT_GE(H5Adelete_by_name(file_id, "parameters/solver", "names", H5P_DEFAULT), 0);
    H5Fclose(file_id);
    const SolverStatistics legacy = H5mdReader(path).solver_statistics();
    EXPECT_EQ(legacy.size(), 1u);
    EXPECT_EQ(std::get<std::int64_t>(legacy.at("steps")), 7);
    const std::string seed = std::string(MESOTHERM_SOURCE_DIR) + "/tests/data/h5md/small-run.h5";
    EXPECT_GT(H5mdReader(seed).solver_statistics().count("rhs_evaluations"), 0u) << "a file of an earlier version";
}

/// Mimics a writer killed mid-append: grows some datasets of the next frame by hand.
TEST_F(H5mdTest, ReaderCountsOnlyCommittedFrames) {
    const std::string path = file("partial.h5");
    write_trajectory(path, make_box(2), random_trajectory(2, 5, 3, 9), false);
    auto grow = [&](const std::string& dataset_path, hsize_t frames, std::int64_t step) {
        const hid_t file_id = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        const hid_t dataset = H5Dopen2(file_id, dataset_path.c_str(), H5P_DEFAULT);
        std::vector<hsize_t> dims = dims_of(file_id, dataset_path);
        dims[0] = frames;
        ASSERT_GE(H5Dset_extent(dataset, dims.data()), 0);
        if (step != h5md_unwritten_step) {
            const hid_t space = H5Dget_space(dataset);
            const hsize_t start = frames - 1, count = 1;
            H5Sselect_hyperslab(space, H5S_SELECT_SET, &start, nullptr, &count, nullptr);
            const hid_t memory = H5Screate_simple(1, &count, nullptr);
            H5Dwrite(dataset, H5T_NATIVE_INT64, memory, space, H5P_DEFAULT, &step);
            H5Sclose(memory);
            H5Sclose(space);
        }
        H5Dclose(dataset);
        H5Fclose(file_id);
    };
    // make_box is periodic along x, so positions come with their H5MD image series; the box
    // edges are a series of their own.
    const std::vector<std::string> series{"box/edges", "position", "image", "velocity", "temperature"};
    // value and time of frame 3 grown in every series, no step yet: still 3 frames.
    for (const auto& name : series) {
        grow("/particles/all/" + name + "/value", 4, h5md_unwritten_step);
        grow("/particles/all/" + name + "/time", 4, h5md_unwritten_step);
    }
    EXPECT_EQ(H5mdReader(path).frame_count(), 3);
    // Every step extended too, but still holding the fill value (a flush cut short): still 3.
    for (const auto& name : series) grow("/particles/all/" + name + "/step", 4, h5md_unwritten_step);
    EXPECT_EQ(H5mdReader(path).frame_count(), 3);
    // position and velocity committed, temperature not: the frame is incomplete, still 3.
    grow("/particles/all/box/edges/step", 4, 1000);
    grow("/particles/all/position/step", 4, 1000);
    grow("/particles/all/image/step", 4, 1000);
    grow("/particles/all/velocity/step", 4, 1000);
    EXPECT_EQ(H5mdReader(path).frame_count(), 3);
    EXPECT_EQ(H5mdReader(path).steps().size(), 3u);
    EXPECT_THROW(H5mdReader(path).read_frame(3), Error);
    // All committed: 4 frames. (The values were never written, so they read as the NaN fill
    // value, which read_state refuses: this is why the writer commits steps last.)
    grow("/particles/all/temperature/step", 4, 1000);
    const H5mdReader reader(path);
    EXPECT_EQ(reader.frame_count(), 4);
    EXPECT_EQ(reader.steps().back(), 1000);
    EXPECT_TRUE(std::isnan(reader.read_frame(3).positions(0, 0)));
    EXPECT_THROW(read_state(path, 3), Error);
}

TEST_F(H5mdTest, XdmfSidecarPointsAtExistingDatasetsWithTheRightShape) {
    for (int dim : {2, 3}) {
        const std::string path = file("movie" + std::to_string(dim) + ".h5");
        const int n = 6, frames = 20;
        const Trajectory t = random_trajectory(dim, n, frames, 5);
        write_trajectory(path, make_box(dim), t, true);
        const std::string xmf_path = xdmf_path_for(path);
        EXPECT_EQ(xmf_path, file("movie" + std::to_string(dim) + ".xmf"));
        const std::string xml = read_text(xmf_path);
        ASSERT_FALSE(xml.empty());
        EXPECT_EQ(xml.rfind("<?xml", 0), 0u);
        EXPECT_NE(xml.find("<Xdmf Version=\"3.0\">"), std::string::npos);
        EXPECT_NE(xml.find("CollectionType=\"Temporal\""), std::string::npos);
        EXPECT_NE(xml.find("</Xdmf>"), std::string::npos);
        EXPECT_NE(xml.find(std::string("GeometryType=\"") + (dim == 2 ? "XY\"" : "XYZ\"")), std::string::npos);

        // Balanced tags: every opened Grid/DataItem/Attribute is closed.
        auto count = [&](const std::string& needle) {
            std::size_t found = 0;
            for (auto at = xml.find(needle); at != std::string::npos; at = xml.find(needle, at + 1)) ++found;
            return found;
        };
        EXPECT_EQ(count("<Grid "), count("</Grid>"));
        EXPECT_EQ(count("<DataItem "), count("</DataItem>"));
        EXPECT_EQ(count("<Attribute "), count("</Attribute>"));
        EXPECT_EQ(count("<Time Value="), static_cast<std::size_t>(frames));
        EXPECT_EQ(count("TopologyType=\"Polyvertex\""), static_cast<std::size_t>(frames));
        EXPECT_EQ(count("Name=\"temperature\""), static_cast<std::size_t>(frames));
        EXPECT_EQ(count("Name=\"velocity\" AttributeType=\"Vector\""), static_cast<std::size_t>(frames));
        EXPECT_EQ(count("Name=\"force\""), static_cast<std::size_t>(frames));
        EXPECT_EQ(count("Name=\"mass\""), static_cast<std::size_t>(frames));

        // Every heavy-data reference names an existing dataset. A whole dataset states its own
        // dims; a frame selection "path|start:stride:count:dims" states the dims of one entry
        // and the dataset's full dims after the last ':'.
        const hid_t file_id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        ASSERT_GE(file_id, 0);
        const std::regex heavy("Dimensions=\"([0-9 ]+)\"[^>]*Format=\"HDF\">([^:<]+):([^<|]+)(\\|[^<]*)?</DataItem>");
        auto dims_in = [](const std::string& text) {
            std::stringstream stated(text);
            std::vector<hsize_t> dims;
            for (hsize_t extent; stated >> extent;) dims.push_back(extent);
            return dims;
        };
        std::size_t references = 0, selections = 0;
        for (auto it = std::sregex_iterator(xml.begin(), xml.end(), heavy); it != std::sregex_iterator(); ++it) {
            ++references;
            EXPECT_EQ((*it)[2].str(), "movie" + std::to_string(dim) + ".h5");
            const std::string dataset = (*it)[3].str();
            ASSERT_TRUE(exists(file_id, dataset)) << dataset;
            const std::vector<hsize_t> full = dims_of(file_id, dataset);
            if (!(*it)[4].matched || (*it)[4].length() == 0) {
                EXPECT_EQ(dims_in((*it)[1].str()), full) << dataset;
                continue;
            }
            ++selections;
            const std::string selection = (*it)[4].str().substr(1);
            EXPECT_EQ(dims_in((*it)[1].str()), std::vector<hsize_t>(full.begin() + 1, full.end())) << dataset;
            EXPECT_EQ(dims_in(selection.substr(selection.rfind(':') + 1)), full) << dataset;
        }
        EXPECT_EQ(references, static_cast<std::size_t>(frames) * 5);  // geometry, T, v, f, mass
        EXPECT_EQ(selections, static_cast<std::size_t>(frames) * 4);
        // Frame selections: "start:stride:count:dims" for frame k is "k 0 [0]:1 1 [1]:1 n [d]:F n [d]".
        const std::string last_slab = dim == 2 ? "|19 0 0:1 1 1:1 6 2:20 6 2" : "|19 0 0:1 1 1:1 6 3:20 6 3";
        EXPECT_NE(xml.find(last_slab), std::string::npos);
        EXPECT_NE(xml.find("<Time Value=\"" + [&] {
            std::ostringstream s;
            s.precision(17);
            s << t.times[7];
            return s.str();
        }() + "\"/>"), std::string::npos);
        H5Fclose(file_id);

        // Regenerating from the file gives the same sidecar.
        EXPECT_EQ(write_xdmf_for(path), xmf_path);
        EXPECT_EQ(read_text(xmf_path), xml);
        EXPECT_FALSE(fs::exists(xmf_path + ".tmp-" + std::to_string(::getpid())));
    }
}

TEST_F(H5mdTest, PeriodicPositionsAreStoredInTheBoxWithTheirImage) {
    // make_box(3): x in [-1.5, 4.5) and z in [2, 9.5) periodic, y free.
    const std::string path = file("wrapped.h5");
    Matrix x(3, 3);
    x.col(0) << -1.5 - 0.5 * 6.0, -4.0, 2.0 + 7.5 * 2.25;  // one box below in x, outside free y, 2 above in z
    x.col(1) << 4.5 + 1.25 * 6.0, 3.0, 5.0;               // 2.25 box lengths above lo in x
    x.col(2) << 0.5, 20.0, 9.5;                            // on the upper z face: wraps to 2
    const Matrix v = Matrix::Zero(3, 3);
    const Vector T = Vector::Ones(3);
    {
        H5mdWriter writer(path, make_box(3), masses_for(3));
        writer.append_frame(0, 0.0, x, v, T);
        writer.close();
    }
    const hid_t file_id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(file_id, 0);
    std::vector<double> stored(9);
    std::vector<int> image(9);
    const hid_t position = H5Dopen2(file_id, "/particles/all/position/value", H5P_DEFAULT);
    const hid_t image_set = H5Dopen2(file_id, "/particles/all/image/value", H5P_DEFAULT);
    ASSERT_GE(position, 0);
    ASSERT_GE(image_set, 0);
    H5Dread(position, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, stored.data());
    H5Dread(image_set, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, image.data());
    H5Dclose(position);
    H5Dclose(image_set);
    H5Fclose(file_id);
    EXPECT_EQ(image, (std::vector<int>{-1, 0, 2, 2, 0, 0, 0, 0, 1}));
    const Box box = make_box(3);
    for (int i = 0; i < 3; ++i)
        for (int axis : {0, 2}) {
            EXPECT_GE(stored[i * 3 + axis], box.lo[axis]) << i << " " << axis;
            EXPECT_LT(stored[i * 3 + axis], box.hi[axis]) << i << " " << axis;
        }
    EXPECT_EQ(stored[1], -4.0);  // free axis untouched
    EXPECT_EQ(stored[8], 2.0);
    EXPECT_TRUE(same_positions(H5mdReader(path).read_frame(0).positions, x));
}

TEST_F(H5mdTest, APositionJustBelowThePeriodicFaceKeepsAConsistentImage) {
    // x = lo - 1e-17: folding rounds it onto the upper face, so it must come back to lo with
    // image 0, not stay at lo with image -1 (that read back one whole edge off).
    const std::string path = file("face.h5");
    Matrix x(3, 1);
    x.col(0) << -1.5 - 1e-17, 0.0, 2.0 - 1e-16;
    {
        H5mdWriter writer(path, make_box(3), masses_for(1));
        writer.append_frame(0, 0.0, x, Matrix::Zero(3, 1), Vector::Ones(1));
        writer.close();
    }
    const Matrix back = H5mdReader(path).read_frame(0).positions;
    EXPECT_LT((back - x).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(H5mdTest, SidecarFollowsTheRunWhileItIsWritten) {
    const std::string path = file("live.h5");
    const Trajectory t = random_trajectory(2, 4, 40, 3);
    H5mdWriter writer(path, make_box(2), masses_for(4));
    auto frames_in_sidecar = [&] {
        const std::string xml = read_text(writer.xdmf_path());
        std::size_t found = 0;
        for (auto at = xml.find("<Time "); at != std::string::npos; at = xml.find("<Time ", at + 1)) ++found;
        return static_cast<int>(found);
    };
    for (int k = 0; k < 40; ++k) {
        writer.append_frame(t.steps[k], t.times[k], t.x[k], t.v[k], t.T[k]);
        const int written = k + 1;
        // Up to date for the first 16 frames, then at most a sixteenth behind.
        EXPECT_LE(frames_in_sidecar(), written);
        EXPECT_GE(frames_in_sidecar(), written - std::max(0, written / 16 - 1)) << "after frame " << k;
        if (written <= 16) {
            EXPECT_EQ(frames_in_sidecar(), written);
        }
    }
    writer.close();
    EXPECT_EQ(frames_in_sidecar(), 40);
}

TEST_F(H5mdTest, ReadStateRejectsNonFiniteValuesNamingTheQuantity) {
    const std::string path = file("nan.h5");
    Trajectory t = random_trajectory(3, 8, 3, 11);
    t.T[1][3] = std::numeric_limits<double>::quiet_NaN();
    t.v[2](2, 5) = std::numeric_limits<double>::infinity();
    write_trajectory(path, make_box(3), t, false);

    const H5mdState good = read_state(path, 0);
    EXPECT_TRUE(same_positions(good.frame.positions, t.x[0]));
    EXPECT_TRUE(same(good.masses, masses_for(8)));

    const std::string temperature_error = message_of([&] { read_state(path, 1); });
    EXPECT_NE(temperature_error.find(path), std::string::npos) << temperature_error;
    EXPECT_NE(temperature_error.find("frame 1"), std::string::npos) << temperature_error;
    EXPECT_NE(temperature_error.find("temperature of particle 3"), std::string::npos) << temperature_error;

    const std::string velocity_error = message_of([&] { read_state(path); });  // last frame
    EXPECT_NE(velocity_error.find("frame 2"), std::string::npos) << velocity_error;
    EXPECT_NE(velocity_error.find("velocity component 2 of particle 5"), std::string::npos) << velocity_error;

    const std::string range_error = message_of([&] { read_state(path, 3); });
    EXPECT_NE(range_error.find("frame 3 does not exist"), std::string::npos) << range_error;
}

TEST_F(H5mdTest, ErrorsNameTheFileAndTheCause) {
    const std::string missing = file("missing.h5");
    std::string message = message_of([&] { H5mdReader reader(missing); });
    EXPECT_NE(message.find(missing), std::string::npos) << message;
    EXPECT_NE(message.find("no such file"), std::string::npos) << message;

    const std::string text = file("text.h5");
    std::ofstream(text) << "not hdf5\n";
    message = message_of([&] { H5mdReader reader(text); });
    EXPECT_NE(message.find("not an HDF5 file"), std::string::npos) << message;

    const std::string plain = file("plain.h5");
    H5Fclose(H5Fcreate(plain.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    message = message_of([&] { H5mdReader reader(plain); });
    EXPECT_NE(message.find("not an H5MD file"), std::string::npos) << message;

    const std::string unwritable = file("no/such/dir/run.h5");
    message = message_of([&] { H5mdWriter writer(unwritable, make_box(2), masses_for(2)); });
    EXPECT_NE(message.find(unwritable), std::string::npos) << message;
    EXPECT_NE(message.find("cannot create"), std::string::npos) << message;

    const std::string path = file("misuse.h5");
    const Trajectory t = random_trajectory(2, 4, 2, 2);
    H5mdWriter writer(path, make_box(2), masses_for(4));
    message = message_of([&] { writer.append_frame(0, 0.0, t.x[0].leftCols(3), t.v[0], t.T[0]); });
    EXPECT_NE(message.find("positions has shape 2 x 3, expected 2 x 4"), std::string::npos) << message;
    writer.append_frame(5, 0.0, t.x[0], t.v[0], t.T[0]);
    message = message_of([&] { writer.append_frame(5, 1.0, t.x[1], t.v[1], t.T[1]); });
    EXPECT_NE(message.find("does not follow step 5"), std::string::npos) << message;
    message = message_of([&] { writer.append_frame(6, 1.0, t.x[1], t.v[1], t.T[1], &t.f[1]); });
    EXPECT_NE(message.find("forces were not stored"), std::string::npos) << message;
    message = message_of([&] { writer.append_observables(6, 1.0, {{"a/b", 1.0}}); });
    EXPECT_NE(message.find("'a/b'"), std::string::npos) << message;
    writer.close();
    message = message_of([&] { writer.append_frame(7, 2.0, t.x[1], t.v[1], t.T[1]); });
    EXPECT_NE(message.find("closed"), std::string::npos) << message;
    EXPECT_EQ(H5mdReader(path).frame_count(), 1);
}

TEST_F(H5mdTest, AFileImageInMemoryReadsAsTheFileDoes) {
    const std::string path = file("image.h5");
    const Trajectory t = random_trajectory(3, 6, 3, 7);
    write_trajectory(path, make_box(3), t, true);
    const std::string bytes = read_text(path);
    {  // both readers closed before the identifier count below
        const H5mdReader from_file(path);
        const H5mdReader from_memory = H5mdReader::from_image(bytes.data(), bytes.size(), "in-memory.h5");
        EXPECT_EQ(from_memory.path(), "in-memory.h5");
        EXPECT_EQ(from_memory.frame_count(), from_file.frame_count());
        EXPECT_EQ(from_memory.steps(), from_file.steps());
        EXPECT_TRUE(same(from_memory.masses(), from_file.masses()));
        for (int k = 0; k < 3; ++k) {
            EXPECT_TRUE(same(from_memory.read_frame(k).positions, from_file.read_frame(k).positions));
            EXPECT_TRUE(same(*from_memory.read_frame(k).forces, *from_file.read_frame(k).forces));
    }
    EXPECT_EQ(from_memory.observable("total_energy").values, from_file.observable("total_energy").values);
    }

    {  // two images of one name open at once: each reads its own bytes
        const std::string other_path = file("other.h5");
        write_trajectory(other_path, make_box(2), random_trajectory(2, 4, 2, 8), false);
        const std::string other = read_text(other_path);
        const H5mdReader first = H5mdReader::from_image(bytes.data(), bytes.size(), "same.h5");
        const H5mdReader second = H5mdReader::from_image(other.data(), other.size(), "same.h5");
        EXPECT_EQ(first.dimension(), 3);
        EXPECT_EQ(second.dimension(), 2);
        EXPECT_EQ(second.frame_count(), 2);
    }

    std::string message = message_of([&] { H5mdReader::from_image(bytes.data(), 0, "empty.h5"); });
    EXPECT_NE(message.find("H5MD file 'empty.h5': not an HDF5 file"), std::string::npos) << message;
    message = message_of([&] { H5mdReader::from_image(bytes.data(), bytes.size() / 2, "cut.h5"); });
    EXPECT_NE(message.find("H5MD file 'cut.h5'"), std::string::npos) << message;
    EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0) << "an HDF5 identifier was left open";
}

// Inputs fuzz_h5md_reader reported: two with a leak inside libhdf5 1.10 (an object header it
// fails to load; fuzz/lsan-hdf5.supp), one whose local heap claims 1.4e15 bytes (libhdf5 asks
// malloc for them, gets NULL and fails). mesotherm's side is a named error and no identifier
// left open, read from disk or from memory.
TEST_F(H5mdTest, DamagedFilesFromTheFuzzerAreANamedErrorAndLeaveNoIdentifierOpen) {
    for (const char* name : {"damaged-object-header.h5", "damaged-object-header-2.h5", "damaged-local-heap-size.h5",
                             "damaged-dataset-layout.h5", "damaged-huge-lower-corner.h5",
                             "damaged-chunk-size.h5"}) {
        const std::string path = std::string(MESOTHERM_SOURCE_DIR) + "/tests/data/h5md/" + name;
        const std::string bytes = read_text(path);
        ASSERT_GT(bytes.size(), 1000u) << path;
        const auto read_all = [](const H5mdReader& reader) {
            for (std::int64_t k = 0; k < reader.frame_count(); ++k) (void)reader.read_frame(k);
            for (const std::string& observable : reader.observable_names()) (void)reader.observable(observable);
            (void)reader.case_text();
            (void)reader.solver_statistics();
        };
        std::string message = message_of([&] { read_all(H5mdReader(path)); });
        EXPECT_NE(message.find("H5MD file '" + path + "': "), std::string::npos) << message;
        message = message_of([&] { read_all(H5mdReader::from_image(bytes.data(), bytes.size(), name)); });
        EXPECT_NE(message.find(std::string("H5MD file '") + name + "': "), std::string::npos) << message;
        EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0) << name << ": an HDF5 identifier was left open";
    }
}

TEST_F(H5mdTest, ADatasetClaimingMoreThanItStoresIsRefusedBeforeAnythingIsAllocated) {
    // The fuzzer's input: a box/lower_corner of 134,217,730 values in 16 stored bytes.
    const std::string path = std::string(MESOTHERM_SOURCE_DIR) + "/tests/data/h5md/damaged-huge-lower-corner.h5";
    const std::string message = message_of([&] { (void)H5mdReader(path); });
    EXPECT_NE(message.find("box lower_corner (one value per axis) declares 134217730 elements but stores only 16 bytes"),
              std::string::npos)
        << message;
}

TEST_F(H5mdTest, ADamagedAttributeTableIsNeverIteratedSoTheFileStillReads) {
    // The fuzzer's input: /parameters/solver's attribute table is damaged; iterating it
    // (H5Aiterate2) made libhdf5 1.10 close entries it never opened, a SEGV in H5A__close. The
    // statistics are now opened by their listed names, and the rest of the file is sound.
    const std::string path = std::string(MESOTHERM_SOURCE_DIR) + "/tests/data/h5md/damaged-attribute-table.h5";
    {
        const H5mdReader reader(path);
        for (std::int64_t k = 0; k < reader.frame_count(); ++k) (void)reader.read_frame(k);
        (void)reader.case_text();
        EXPECT_GT(reader.solver_statistics().count("steps"), 0u);
    }
    EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0) << "an HDF5 identifier was left open";
}

TEST_F(H5mdTest, AChunkClaimingMoreThanTheFileHoldsIsRefusedBeforeLibhdf5AllocatesIt) {
    // The fuzzer's input: velocity/value's first chunk of 128 bytes claims 2,348,810,368 bytes
    // in a 167,746-byte file; libhdf5's H5Dread asked malloc for all of it.
    const std::string path = std::string(MESOTHERM_SOURCE_DIR) + "/tests/data/h5md/damaged-chunk-size.h5";
    const std::string message = message_of([&] { (void)H5mdReader(path); });
    EXPECT_NE(message.find("'particles/all/velocity/value' claims 2348810624 bytes of storage in a file of 167746 bytes"),
              std::string::npos)
        << message;
}

TEST_F(H5mdTest, H5pyOpensTheFile) {
    // Debian's python3 carries python3-h5py (scripts/install-deps); a pyenv python3 first on
    // PATH usually does not.
    if (std::system("/usr/bin/python3 -c 'import h5py' > /dev/null 2>&1") != 0)
        GTEST_SKIP() << "python3-h5py is not installed for /usr/bin/python3; skipping the h5py cross-check";
    const std::string path = file("h5py.h5");
    write_trajectory(path, make_box(3), random_trajectory(3, 5, 3, 4), false);
    const std::string script =
        "import h5py, sys\n"
        "f = h5py.File(sys.argv[1], 'r')\n"
        "assert list(f['h5md'].attrs['version']) == [1, 1]\n"
        "assert f['particles/all/position/value'].shape == (3, 5, 3)\n"
        "assert f['particles/all/temperature/value'].shape == (3, 5)\n";
    const std::string script_path = file("check.py");
    std::ofstream(script_path) << script;
    EXPECT_EQ(std::system(("/usr/bin/python3 " + script_path + " " + path).c_str()), 0);
}

}  // namespace
}  // namespace mesotherm
