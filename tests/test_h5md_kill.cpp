// Kill safety of the H5MD writer: a child writes frames in a loop and reports each flushed
// frame through a pipe; the parent SIGKILLs it at a random later moment and then opens the
// file, which must hold every reported frame with exactly the values written.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <string>
#include <thread>

#include "mesotherm/error.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/io/h5md_writer.hpp"
#include "mesotherm/io/xdmf.hpp"

namespace mesotherm {
namespace {

namespace fs = std::filesystem;

constexpr int dim = 3;
constexpr int particles = 300;

/// Frame @p k's arrays, derived from k alone so the parent can recompute them.
struct FrameValues {
    Matrix x, v, f;
    Vector T;
};

FrameValues frame_values(std::int64_t k) {
    FrameValues values;
    values.x = Matrix(dim, particles);
    values.v = Matrix(dim, particles);
    values.f = Matrix(dim, particles);
    values.T = Vector(particles);
    for (int i = 0; i < particles; ++i) {
        for (int c = 0; c < dim; ++c) {
            values.x(c, i) = 1000.0 * static_cast<double>(k) + 3.0 * i + c;
            values.v(c, i) = -static_cast<double>(k) + 0.001 * i;
            values.f(c, i) = 0.5 * static_cast<double>(k * (c + 1));
        }
        values.T[i] = 1.0 + 0.01 * static_cast<double>(k) + 1e-6 * i;
    }
    return values;
}

std::int64_t step_of(std::int64_t k) { return 10 * k + 3; }
double time_of(std::int64_t k) { return 0.125 * static_cast<double>(k); }

/// The child's whole life: write frames until killed, reporting each after it is flushed.
[[noreturn]] void write_until_killed(const std::string& path, int report_fd) {
    try {
        Box box;
        box.dim = dim;
        box.hi = Vec3(50.0, 60.0, 70.0);
        box.boundary = {Boundary::Periodic, Boundary::Periodic, Boundary::Free};
        H5mdWriter writer(path, box, Vector::Ones(particles));
        for (std::int64_t k = 0; k < 200000; ++k) {
            const FrameValues values = frame_values(k);
            writer.append_frame(step_of(k), time_of(k), values.x, values.v, values.T, &values.f);
            writer.append_observables(step_of(k), time_of(k), {{"kinetic_energy", 0.5 * static_cast<double>(k)}});
            const std::int64_t flushed = k + 1;
            if (::write(report_fd, &flushed, sizeof flushed) != sizeof flushed) ::_exit(4);
        }
    } catch (...) {
        ::_exit(3);
    }
    ::_exit(0);
}

class H5mdKillTest : public ::testing::TestWithParam<int> {
protected:
    void SetUp() override {
        std::string pattern = (fs::temp_directory_path() / "mesotherm-kill-XXXXXX").string();
        ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
        dir_ = pattern;
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path dir_;
};

TEST_P(H5mdKillTest, EveryReportedFrameSurvivesSigkill) {
    const std::string path = (dir_ / "killed.h5").string();
    std::mt19937 rng(static_cast<unsigned>(GetParam()) * 7919u + 1u);
    const std::int64_t wait_for = std::uniform_int_distribution<int>(3, 25)(rng);
    const int extra_delay_us = std::uniform_int_distribution<int>(0, 30000)(rng);

    int channel[2];
    ASSERT_EQ(::pipe(channel), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        ::close(channel[0]);
        write_until_killed(path, channel[1]);
    }
    ::close(channel[1]);
    std::int64_t reported = 0;
    while (reported < wait_for) {
        std::int64_t value = 0;
        ASSERT_EQ(::read(channel[0], &value, sizeof value), static_cast<ssize_t>(sizeof value))
            << "the child stopped before reporting " << wait_for << " frames";
        reported = value;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(extra_delay_us));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    for (std::int64_t value; ::read(channel[0], &value, sizeof value) == sizeof value;) reported = value;
    ::close(channel[0]);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the child ended by itself (status " << status << ")";

    const H5mdReader reader(path);
    const std::int64_t frames = reader.frame_count();
    // Every reported frame is there; at most one more (flushed, killed before reporting).
    EXPECT_GE(frames, reported);
    EXPECT_LE(frames, reported + 1);
    ASSERT_TRUE(reader.has_forces());
    for (std::int64_t k = 0; k < frames; ++k) {
        const H5mdFrame frame = reader.read_frame(k);
        const FrameValues want = frame_values(k);
        ASSERT_EQ(frame.step, step_of(k));
        ASSERT_EQ(frame.time, time_of(k));
        ASSERT_TRUE((frame.positions.array() == want.x.array()).all()) << "frame " << k;
        ASSERT_TRUE((frame.velocities.array() == want.v.array()).all()) << "frame " << k;
        ASSERT_TRUE((frame.temperatures.array() == want.T.array()).all()) << "frame " << k;
        ASSERT_TRUE((frame.forces->array() == want.f.array()).all()) << "frame " << k;
    }
    const H5mdObservable kinetic = reader.observable("kinetic_energy");
    EXPECT_GE(static_cast<std::int64_t>(kinetic.values.size()), reported);
    for (std::size_t k = 0; k < kinetic.values.size(); ++k) EXPECT_EQ(kinetic.values[k], 0.5 * static_cast<double>(k));
    EXPECT_NO_THROW(read_state(path, -1));

    // The sidecar of a killed run may lag; it can be regenerated from the file.
    EXPECT_TRUE(fs::exists(xdmf_path_for(path)));
    write_xdmf_for(path);
    std::cout << "killed after " << reported << " reported frames (waited for " << wait_for << ", +"
              << extra_delay_us << " us); file holds " << frames << "\n";
}

INSTANTIATE_TEST_SUITE_P(RandomMoments, H5mdKillTest, ::testing::Range(0, 6));

}  // namespace
}  // namespace mesotherm
