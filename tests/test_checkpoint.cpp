// Checkpoints: exact round trip, H5MD validity, validation errors naming the file, and
// atomic replacement (an error or a SIGKILL mid-write leaves the previous checkpoint whole).

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <thread>

#include "mesotherm/error.hpp"
#include "mesotherm/io/checkpoint.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/io/h5md_writer.hpp"
#include "mesotherm/io/xdmf.hpp"

namespace mesotherm {
namespace {

namespace fs = std::filesystem;

class CheckpointTest : public ::testing::Test {
protected:
    void SetUp() override {
        std::string pattern = (fs::temp_directory_path() / "mesotherm-checkpoint-XXXXXX").string();
        ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
        dir_ = pattern;
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string file(const std::string& name) const { return (dir_ / name).string(); }

    fs::path dir_;
};

/// A checkpoint whose every value is derived from @p label, so any mix of two writes shows.
CheckpointData labelled_data(int dim, int n, std::int64_t label) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(label) + 17);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    CheckpointData data;
    data.time = 0.5 * static_cast<double>(label);
    data.step = label;
    data.box.dim = dim;
    data.box.lo = Vec3(-1.0, -2.0, -3.0);
    data.box.hi = Vec3(10.0, 20.0, 30.0);
    data.box.boundary = {Boundary::Free, Boundary::Periodic, Boundary::Periodic};
    data.masses = Vector::Constant(n, 1.0 + static_cast<double>(label));
    data.x = Matrix(dim, n);
    data.v = Matrix(dim, n);
    data.T = Vector(n);
    for (int i = 0; i < n; ++i) {
        for (int c = 0; c < dim; ++c) {
            data.x(c, i) = static_cast<double>(label) + uniform(rng);
            data.v(c, i) = -static_cast<double>(label) + uniform(rng);
        }
        data.T[i] = static_cast<double>(label) + uniform(rng);
    }
    data.case_text = "# checkpoint " + std::to_string(label) + "\n[system]\ndimension = " + std::to_string(dim) + "\n";
    data.extra = {{"heat_in", 1.25 * static_cast<double>(label)}, {"dissipated", 1e-300}};
    data.counters = {{"label", label}, {"rhs_evaluations", 1234567890123}};
    return data;
}

bool same(const Matrix& a, const Matrix& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() && (a.array() == b.array()).all();
}

void expect_equal(const CheckpointData& got, const CheckpointData& want) {
    EXPECT_EQ(got.time, want.time);
    EXPECT_EQ(got.step, want.step);
    EXPECT_EQ(got.box.dim, want.box.dim);
    for (int axis = 0; axis < want.box.dim; ++axis) {
        EXPECT_EQ(got.box.lo[axis], want.box.lo[axis]);
        EXPECT_DOUBLE_EQ(got.box.hi[axis], want.box.hi[axis]);
        EXPECT_EQ(got.box.boundary[axis], want.box.boundary[axis]);
    }
    EXPECT_TRUE(same(got.masses, want.masses));
    EXPECT_TRUE(same(got.x, want.x));
    EXPECT_TRUE(same(got.v, want.v));
    EXPECT_TRUE(same(got.T, want.T));
    EXPECT_EQ(got.case_text, want.case_text);
    EXPECT_EQ(got.extra, want.extra);
    EXPECT_EQ(got.counters, want.counters);
}

std::string message_of(const std::function<void()>& action) {
    try {
        action();
    } catch (const Error& error) {
        return error.what();
    }
    return "(no error)";
}

TEST_F(CheckpointTest, RoundTripIsExact) {
    for (int dim : {2, 3}) {
        const std::string path = file("state" + std::to_string(dim) + ".h5");
        const CheckpointData data = labelled_data(dim, 13, 7);
        write_checkpoint(path, data);
        expect_equal(read_checkpoint(path), data);
    }
}

TEST_F(CheckpointTest, IsAnH5mdFileWithOneFrameAndASidecar) {
    const std::string path = file("state.h5");
    const CheckpointData data = labelled_data(3, 9, 4);
    write_checkpoint(path, data);
    const H5mdReader reader(path);
    EXPECT_EQ(reader.frame_count(), 1);
    EXPECT_EQ(reader.particle_count(), 9);
    EXPECT_TRUE(same(reader.read_frame(0).positions, data.x));
    EXPECT_EQ(reader.case_text(), data.case_text);
    EXPECT_TRUE(fs::exists(xdmf_path_for(path)));
    EXPECT_TRUE(same(read_state(path, 0).frame.temperatures, data.T));
    // Nothing temporary is left behind.
    for (const auto& entry : fs::directory_iterator(dir_))
        EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
}

TEST_F(CheckpointTest, FailedWriteLeavesThePreviousCheckpoint) {
    const std::string path = file("state.h5");
    const CheckpointData old_data = labelled_data(2, 10, 1);
    write_checkpoint(path, old_data);

    CheckpointData bad = labelled_data(2, 10, 2);
    bad.v(1, 6) = std::numeric_limits<double>::quiet_NaN();
    std::string message = message_of([&] { write_checkpoint(path, bad); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("velocity of particle 6"), std::string::npos) << message;
    expect_equal(read_checkpoint(path), old_data);

    // A failure inside the write itself (the temporary file cannot be created).
    const std::string temporary = path + ".tmp-" + std::to_string(::getpid());
    fs::create_directories(temporary + "/blocker");
    message = message_of([&] { write_checkpoint(path, labelled_data(2, 10, 3)); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
    expect_equal(read_checkpoint(path), old_data);
    fs::remove_all(temporary);

    // And a successful write replaces it.
    const CheckpointData new_data = labelled_data(2, 10, 4);
    write_checkpoint(path, new_data);
    expect_equal(read_checkpoint(path), new_data);
}

TEST_F(CheckpointTest, ValidationNamesTheProblem) {
    const std::string path = file("bad.h5");
    CheckpointData data = labelled_data(3, 5, 1);
    data.x = Matrix::Zero(2, 5);
    std::string message = message_of([&] { write_checkpoint(path, data); });
    EXPECT_NE(message.find("x has shape 2 x 5, expected 3 x 5"), std::string::npos) << message;
    data = labelled_data(3, 5, 1);
    data.masses[2] = 0.0;
    message = message_of([&] { write_checkpoint(path, data); });
    EXPECT_NE(message.find("mass of particle 2"), std::string::npos) << message;
    data = labelled_data(3, 5, 1);
    data.extra["heat_in"] = std::numeric_limits<double>::infinity();
    message = message_of([&] { write_checkpoint(path, data); });
    EXPECT_NE(message.find("extra value 'heat_in'"), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(path));
}

TEST_F(CheckpointTest, ReadingRejectsWhatIsNotACheckpoint) {
    const std::string missing = file("missing.h5");
    std::string message = message_of([&] { read_checkpoint(missing); });
    EXPECT_NE(message.find(missing), std::string::npos) << message;
    EXPECT_NE(message.find("no such file"), std::string::npos) << message;

    const CheckpointData data = labelled_data(2, 4, 1);
    const std::string trajectory = file("trajectory.h5");
    {
        H5mdWriter writer(trajectory, data.box, data.masses);
        writer.append_frame(0, 0.0, data.x, data.v, data.T);
        writer.append_frame(1, 0.1, data.x, data.v, data.T);
    }
    message = message_of([&] { read_checkpoint(trajectory); });
    EXPECT_NE(message.find("2 frames"), std::string::npos) << message;

    const std::string one_frame = file("one_frame.h5");
    {
        H5mdWriter writer(one_frame, data.box, data.masses);
        writer.append_frame(0, 0.0, data.x, data.v, data.T);
    }
    message = message_of([&] { read_checkpoint(one_frame); });
    EXPECT_NE(message.find(one_frame), std::string::npos) << message;
    EXPECT_NE(message.find("no /checkpoint group"), std::string::npos) << message;
}

/// A child rewrites the same checkpoint in a loop and is killed at random moments: whatever
/// the moment, the file must be one complete checkpoint (all values from one label).
TEST_F(CheckpointTest, SigkillDuringAWriteLeavesOneCompleteCheckpoint) {
    const std::string path = file("killed.h5");
    const int n = 20000;  // ~1.3 MB per checkpoint, so a write takes a while
    std::mt19937 rng(2024);
    std::uniform_int_distribution<int> delay_us(0, 40000);
    for (int round = 0; round < 4; ++round) {
        int channel[2];
        ASSERT_EQ(::pipe(channel), 0);
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            ::close(channel[0]);
            for (std::int64_t label = 100 * round; label < 100 * round + 1000; ++label) {
                try {
                    write_checkpoint(path, labelled_data(3, n, label), CheckpointOptions{false});
                } catch (...) {
                    ::_exit(3);
                }
                if (::write(channel[1], &label, sizeof label) != sizeof label) ::_exit(4);
            }
            ::_exit(0);
        }
        ::close(channel[1]);
        std::int64_t first = -1;
        ASSERT_EQ(::read(channel[0], &first, sizeof first), static_cast<ssize_t>(sizeof first));
        std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
        ::kill(child, SIGKILL);
        int status = 0;
        ::waitpid(child, &status, 0);
        std::int64_t last = first;
        for (std::int64_t label; ::read(channel[0], &label, sizeof label) == sizeof label;) last = label;
        ::close(channel[0]);
        ASSERT_TRUE(WIFSIGNALED(status)) << "the child ended by itself (status " << status << ")";

        const CheckpointData got = read_checkpoint(path);
        // The file holds the last reported checkpoint or the one after it, never a mix.
        EXPECT_GE(got.step, last);
        EXPECT_LE(got.step, last + 1);
        expect_equal(got, labelled_data(3, n, got.step));
        for (const auto& entry : fs::directory_iterator(dir_))
            if (entry.path().string().find(".tmp-") != std::string::npos) fs::remove(entry.path());
    }
}

}  // namespace
}  // namespace mesotherm
