// `mesotherm run`, `restart`, `info` and `check` end to end: the H5MD layout of each example,
// bad input rejected before any file is written, a SIGKILL'ed run that restarts to the same
// answer, a clean stop on SIGINT, and the JSON of `check`.
#if __has_include(<hdf5.h>)
#include <hdf5.h>
#else
#include <hdf5/serial/hdf5.h>
#endif

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_files.hpp"

#include "mesotherm/io/checkpoint.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/io/h5md_writer.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mesotherm;

const fs::path source_dir = MESOTHERM_SOURCE_DIR;
const fs::path bad_cases_dir = source_dir / "tests" / "data" / "cases";
const fs::path examples_dir = source_dir / "examples";

struct Outcome {
    int status = -1;
    std::string out;
    std::string err;
};

using mesotherm::testing::slurp;

fs::path scratch_root() { return mesotherm::testing::process_scratch("mesotherm_run_"); }


// A fresh directory per test.
fs::path scratch(const std::string& name) {
    const fs::path dir = scratch_root() / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// Starts the CLI with @p args, stdout and stderr into files in @p dir.
pid_t spawn_cli(const std::vector<std::string>& args, const fs::path& dir) {
    const std::string out = (dir / "stdout").string(), err = (dir / "stderr").string();
    std::vector<std::string> words = {MESOTHERM_CLI_PATH};
    words.insert(words.end(), args.begin(), args.end());
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(out_fd, 1);
        ::dup2(err_fd, 2);
        std::vector<char*> argv;
        for (std::string& word : words) argv.push_back(word.data());
        argv.push_back(nullptr);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    return pid;
}

// Kills a child still running when a test ends early (an ASSERT failed), so no run outlives it.
struct ChildGuard {
    pid_t pid;
    ~ChildGuard() {
        if (pid > 0 && ::waitpid(pid, nullptr, WNOHANG) == 0) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, nullptr, 0);
        }
    }
};

Outcome finish(pid_t pid, const fs::path& dir) {
    int raw = 0;
    ::waitpid(pid, &raw, 0);
    Outcome outcome;
    outcome.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    outcome.out = slurp(dir / "stdout");
    outcome.err = slurp(dir / "stderr");
    return outcome;
}

Outcome run_cli(const std::vector<std::string>& args, const fs::path& dir) { return finish(spawn_cli(args, dir), dir); }

std::vector<std::string> bad_case_names() { return mesotherm::testing::toml_stems(bad_cases_dir); }

void expect_bad_input(const Outcome& outcome, const std::string& fragment) {
    EXPECT_EQ(outcome.status, 2) << outcome.err;
    EXPECT_EQ(outcome.out, "") << "nothing may reach stdout on bad input";
    EXPECT_EQ(outcome.err.rfind("mesotherm: error: ", 0), 0u) << outcome.err;
    EXPECT_EQ(std::count(outcome.err.begin(), outcome.err.end(), '\n'), 1) << "one line: " << outcome.err;
    EXPECT_NE(outcome.err.find(fragment), std::string::npos) << "expected '" << fragment << "' in " << outcome.err;
}

// ---- HDF5 layout checks with the C API -------------------------------------------------

std::vector<hsize_t> dataset_shape(hid_t file, const std::string& path) {
    std::vector<hsize_t> shape;
    if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0) return shape;
    const hid_t dataset = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
    if (dataset < 0) return shape;
    const hid_t space = H5Dget_space(dataset);
    const int rank = H5Sget_simple_extent_ndims(space);
    shape.resize(rank > 0 ? rank : 0);
    if (rank > 0) H5Sget_simple_extent_dims(space, shape.data(), nullptr);
    H5Sclose(space);
    H5Dclose(dataset);
    if (rank == 0) shape.push_back(0);  // scalar: mark as present
    return shape;
}

bool link_exists(hid_t file, const std::string& path) {
    // Check every prefix, as H5Lexists requires.
    std::size_t position = 1;
    while (true) {
        const std::size_t slash = path.find('/', position);
        const std::string prefix = path.substr(0, slash);
        if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
        if (slash == std::string::npos) return true;
        position = slash + 1;
    }
}

void expect_h5md_layout(const fs::path& path, int dim, hsize_t particles, hsize_t frames) {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(file, 0) << path;
    EXPECT_TRUE(link_exists(file, "/h5md"));
    EXPECT_GT(H5Aexists_by_name(file, "/h5md", "version", H5P_DEFAULT), 0);
    for (const char* name : {"box", "mass", "position", "velocity", "temperature"})
        EXPECT_TRUE(link_exists(file, std::string("/particles/all/") + name)) << name;
    EXPECT_EQ(dataset_shape(file, "/particles/all/mass"), (std::vector<hsize_t>{particles}));
    for (const char* name : {"position", "velocity"}) {
        const std::string base = std::string("/particles/all/") + name;
        EXPECT_EQ(dataset_shape(file, base + "/value"), (std::vector<hsize_t>{frames, particles, hsize_t(dim)})) << name;
        EXPECT_EQ(dataset_shape(file, base + "/step"), (std::vector<hsize_t>{frames})) << name;
        EXPECT_EQ(dataset_shape(file, base + "/time"), (std::vector<hsize_t>{frames})) << name;
    }
    EXPECT_EQ(dataset_shape(file, "/particles/all/temperature/value"), (std::vector<hsize_t>{frames, particles}));
    for (const char* name : {"kinetic_energy", "potential_energy", "thermal_energy", "total_energy", "dissipated_energy"}) {
        const std::string base = std::string("/observables/") + name;
        EXPECT_EQ(dataset_shape(file, base + "/value"), (std::vector<hsize_t>{frames})) << name;
        EXPECT_EQ(dataset_shape(file, base + "/time"), (std::vector<hsize_t>{frames})) << name;
        EXPECT_EQ(dataset_shape(file, base + "/step"), (std::vector<hsize_t>{frames})) << name;
    }
    EXPECT_FALSE(dataset_shape(file, "/parameters/case").empty()) << "/parameters/case missing";
    H5Fclose(file);
}

// ---- the examples -------------------------------------------------------------------------

class ExampleRun : public ::testing::TestWithParam<std::string> {};

TEST_P(ExampleRun, WritesTheH5mdLayoutAndASummary) {
    const fs::path dir = scratch("example_" + GetParam());
    const fs::path output = dir / "nested" / "out.h5";
    const Outcome outcome = run_cli({"run", (examples_dir / (GetParam() + ".toml")).string(), "--output",
                                     output.string(), "--set", "run.t_end=0.2", "--set", "run.output_interval=0.1"},
                                    dir);
    ASSERT_EQ(outcome.status, 0) << outcome.err;
    for (const char* word : {"energy budget", "kinetic", "dissipated", "reservoir heat", "prescribed work",
                             "H(t) - H(start)", "steps"})
        EXPECT_NE(outcome.out.find(word), std::string::npos) << word << " missing from\n" << outcome.out;
    const H5mdReader reader(output.string());
    expect_h5md_layout(output, reader.dimension(), hsize_t(reader.particle_count()), 3);
    EXPECT_EQ(reader.frame_count(), 3);
    EXPECT_NEAR(reader.times().back(), 0.2, 1e-12);
    EXPECT_TRUE(fs::exists(dir / "nested" / "out.checkpoint.h5"));
    // The recorded case is the case as run: the overrides are in it.
    EXPECT_NE(reader.case_text().find("t_end = 0.2"), std::string::npos) << reader.case_text();

    const Outcome info = run_cli({"info", output.string()}, dir);
    ASSERT_EQ(info.status, 0) << info.err;
    for (const char* word : {"frames        3", "particles", "dimension", "box", "[potential]", "solver statistics",
                             "rhs_evaluations"})
        EXPECT_NE(info.out.find(word), std::string::npos) << word << " missing from\n" << info.out;
}

INSTANTIATE_TEST_SUITE_P(Examples, ExampleRun,
                         ::testing::Values("melting-slab", "viscous-squeeze", "shear-heating", "die-geometry"),
                         [](const auto& info) {
                             std::string name = info.param;
                             std::replace(name.begin(), name.end(), '-', '_');
                             return name;
                         });

// ---- bad input: exit 2, one line, nothing written -----------------------------------------

class RunBadCase : public ::testing::TestWithParam<std::string> {};

TEST_P(RunBadCase, ExitsTwoAndWritesNothing) {
    const fs::path path = bad_cases_dir / (GetParam() + ".toml");
    std::ifstream file(path);
    std::string first_line;
    std::getline(file, first_line);
    const std::string fragment = first_line.substr(std::string("# expect: ").size());
    const fs::path dir = scratch("bad_" + GetParam());
    const fs::path output = dir / "never" / "out.h5";
    expect_bad_input(run_cli({"run", path.string(), "--output", output.string()}, dir), fragment);
    EXPECT_FALSE(fs::exists(dir / "never")) << "an output directory was created for bad input";
}

INSTANTIATE_TEST_SUITE_P(CaseFiles, RunBadCase, ::testing::ValuesIn(bad_case_names()),
                         [](const auto& info) { return info.param; });

TEST(CliRun, AtLeastFifteenBadCasesForTheRunSections) {
    int run_sections = 0;
    for (const std::string& name : bad_case_names()) {
        const std::string text = slurp(bad_cases_dir / (name + ".toml"));
        for (const char* section : {"[dissipation]", "[heat]", "[[group]]", "[group]", "[integrator]", "[run]",
                                    "initial_state", "thermal_velocity", "overlap"})
            if (text.find(section) != std::string::npos) {
                ++run_sections;
                break;
            }
    }
    EXPECT_GE(run_sections, 15);
}

// A small, fast case used by the state, kill and signal tests.
std::string small_case(const std::string& extra = "") {
    return "[system]\ncells = [4, 3]\nboundary = [\"free\", \"free\"]\ntemperature = 0.2\n"
           "thermal_velocity = {temperature = 0.05, seed = 3}\n\n"
           "[potential]\nmixing = \"linear\"\n\n[dissipation]\neta = 0.5\nzeta = 0.5\n\n"
           "[heat]\nconductivity = 0.5\n\n"
           "[integrator]\nrtol = 1e-9\natol = 1e-11\n\n" + extra;
}

fs::path write_text(const fs::path& path, const std::string& text) {
    std::ofstream file(path);
    file << text;
    return path;
}

// ---- initial_state -------------------------------------------------------------------------

TEST(CliRun, InitialStateContinuesFromTheLastFrameAndRejectsNaNAndOverlaps) {
    const fs::path dir = scratch("initial_state");
    const fs::path first = dir / "first.h5";
    const fs::path first_case = write_text(dir / "first.toml", small_case("[run]\nt_end = 0.3\noutput_interval = 0.1\n"));
    ASSERT_EQ(run_cli({"run", first_case.string(), "--output", first.string(), "--quiet"}, dir).status, 0);
    const H5mdFrame last = H5mdReader(first.string()).read_frame(-1);

    // A case reading the state: the run's first frame is the file's last.
    const fs::path second_case = write_text(
        dir / "second.toml", "[system]\ninitial_state = \"first.h5\"\n\n[run]\nt_end = 0.1\noutput_interval = 0.1\n");
    const fs::path second = dir / "second.h5";
    const Outcome ok = run_cli({"run", second_case.string(), "--output", second.string(), "--quiet"}, dir);
    ASSERT_EQ(ok.status, 0) << ok.err;
    const H5mdReader reader(second.string());
    const H5mdFrame start = reader.read_frame(0);
    EXPECT_EQ((start.positions - last.positions).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((start.temperatures - last.temperatures).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_NE(reader.case_text().find((dir / "first.h5").lexically_normal().string()), std::string::npos)
        << "the recorded case names the state file by its absolute path";

    // A NaN temperature in the state file.
    fs::copy_file(first, dir / "nan.h5");
    {
        const hid_t file = H5Fopen((dir / "nan.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        ASSERT_GE(file, 0);
        const hid_t dataset = H5Dopen2(file, "/particles/all/temperature/value", H5P_DEFAULT);
        const hid_t space = H5Dget_space(dataset);
        hsize_t dims[2] = {0, 0};
        H5Sget_simple_extent_dims(space, dims, nullptr);
        std::vector<double> values(dims[0] * dims[1]);
        H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
        values[(dims[0] - 1) * dims[1] + 5] = NAN;
        H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
        H5Sclose(space);
        H5Dclose(dataset);
        H5Fclose(file);
    }
    const fs::path nan_case = write_text(dir / "nan.toml", "[system]\ninitial_state = \"nan.h5\"\n");
    expect_bad_input(run_cli({"run", nan_case.string(), "--output", (dir / "never" / "x.h5").string()}, dir),
                     "system.initial_state:");
    EXPECT_FALSE(fs::exists(dir / "never"));

    // Two particles 0.3 r0 apart.
    {
        Box box;
        box.dim = 2;
        box.lo = Vec3(-5, -5, 0);
        box.hi = Vec3(5, 5, 1);
        Matrix x(2, 3);
        x << 0.0, 0.3, 2.0, 0.0, 0.0, 0.0;
        H5mdWriter writer((dir / "overlap.h5").string(), box, Vector::Ones(3));
        writer.append_frame(0, 0.0, x, Matrix::Zero(2, 3), Vector::Zero(3));
        writer.close();
    }
    const fs::path overlap_case = write_text(dir / "overlap.toml", "[system]\ninitial_state = \"overlap.h5\"\n");
    const Outcome overlap = run_cli({"run", overlap_case.string(), "--output", (dir / "never" / "x.h5").string()}, dir);
    expect_bad_input(overlap, "particles 0 and 1 overlap");
    expect_bad_input(overlap, overlap_case.string());
    EXPECT_FALSE(fs::exists(dir / "never"));
}

// ---- kill, restart, SIGINT -----------------------------------------------------------------

double rms_difference(const Matrix& a, const Matrix& b) {
    return std::sqrt((a - b).squaredNorm() / double(a.cols()));
}

// Waits until @p path exists (at most @p seconds).
bool wait_for(const fs::path& path, double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
        if (fs::exists(path)) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
}

TEST(CliRun, SigkilledRunKeepsItsFramesAndRestartsToTheUninterruptedAnswer) {
    const fs::path dir = scratch("kill");
    const fs::path case_path =
        write_text(dir / "kill.toml", small_case("[run]\nt_end = 1000.0\noutput_interval = 0.05\ncheckpoint_interval = 0.05\n"));
    const fs::path output = dir / "killed.h5";
    const fs::path checkpoint = dir / "killed.checkpoint.h5";
    const pid_t pid = spawn_cli({"run", case_path.string(), "--output", output.string(), "--quiet"}, dir);
    const ChildGuard guard{pid};
    ASSERT_TRUE(wait_for(checkpoint, 60.0)) << "no checkpoint appeared";
    // Killed some way into its writing (frames and checkpoints every 0.05). A fixed seed (the
    // delay is 351 ms with libstdc++), so a failure reproduces with the same delay; where it
    // lands in the writing still varies with the machine's speed (test_h5md_kill kills at many
    // seeded points).
    std::mt19937 random(25);
    std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(20, 400)(random)));
    ::kill(pid, SIGKILL);
    int raw = 0;
    ::waitpid(pid, &raw, 0);
    ASSERT_TRUE(WIFSIGNALED(raw)) << "the run ended before it was killed";

    const H5mdReader killed(output.string());
    ASSERT_GE(killed.frame_count(), 2);
    const auto times = killed.times();
    for (std::size_t k = 0; k < times.size(); ++k) EXPECT_NEAR(times[k], 0.05 * double(k), 1e-9);
    EXPECT_TRUE(killed.read_frame(-1).positions.allFinite());

    const CheckpointData saved = read_checkpoint(checkpoint.string());
    const double t_compare = saved.time + 0.5;
    const fs::path restarted = dir / "restarted.h5";
    const Outcome restart = run_cli({"restart", checkpoint.string(), "--t-end", std::to_string(t_compare), "--output",
                                     restarted.string(), "--quiet"},
                                    dir);
    ASSERT_EQ(restart.status, 0) << restart.err;

    const fs::path reference = dir / "reference.h5";
    const Outcome straight = run_cli({"run", case_path.string(), "--output", reference.string(), "--quiet", "--set",
                                      "run.t_end=" + std::to_string(t_compare)},
                                     dir);
    ASSERT_EQ(straight.status, 0) << straight.err;
    const H5mdFrame a = H5mdReader(restarted.string()).read_frame(-1);
    const H5mdFrame b = H5mdReader(reference.string()).read_frame(-1);
    EXPECT_NEAR(a.time, b.time, 1e-12);
    EXPECT_LT(rms_difference(a.positions, b.positions), 1e-5);
    EXPECT_LT(rms_difference(a.velocities, b.velocities), 1e-5);
    EXPECT_LT((a.temperatures - b.temperatures).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_EQ(H5mdReader(restarted.string()).steps().front(), saved.step) << "step numbering continues";
}

TEST(CliRun, SigintStopsCleanlyWithStatus130AndACheckpoint) {
    const fs::path dir = scratch("sigint");
    const fs::path case_path =
        write_text(dir / "sigint.toml", small_case("[run]\nt_end = 1000.0\noutput_interval = 0.05\n"));
    const fs::path output = dir / "stopped.h5";
    const pid_t pid = spawn_cli({"run", case_path.string(), "--output", output.string()}, dir);
    const ChildGuard guard{pid};
    // Wait for a few frames (the non-TTY progress prints one line per frame).
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    const auto lines = [&] {
        const std::string text = slurp(dir / "stderr");
        return std::count(text.begin(), text.end(), '\n');
    };
    while (std::chrono::steady_clock::now() < until && lines() < 3)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ::kill(pid, SIGINT);
    const Outcome outcome = finish(pid, dir);
    EXPECT_EQ(outcome.status, 130) << outcome.err;
    EXPECT_NE(outcome.out.find("stopped at t ="), std::string::npos) << outcome.out;
    EXPECT_NE(outcome.err.find("mesotherm restart"), std::string::npos) << outcome.err;
    const H5mdReader reader(output.string());
    EXPECT_GE(reader.frame_count(), 3);
    EXPECT_FALSE(reader.solver_statistics().empty()) << "a clean stop finishes the file";
    const CheckpointData saved = read_checkpoint((dir / "stopped.checkpoint.h5").string());
    EXPECT_GE(saved.time, reader.times().back());
    EXPECT_LT(saved.time, 1000.0);
}

TEST(CliRun, RestartRejectsAnEndBeforeTheCheckpoint) {
    const fs::path dir = scratch("restart_bad");
    const fs::path case_path = write_text(dir / "c.toml", small_case("[run]\nt_end = 0.2\noutput_interval = 0.1\n"));
    ASSERT_EQ(run_cli({"run", case_path.string(), "--output", (dir / "o.h5").string(), "--quiet"}, dir).status, 0);
    expect_bad_input(run_cli({"restart", (dir / "o.checkpoint.h5").string(), "--t-end", "0.1"}, dir),
                     "not before run.t_end");
    expect_bad_input(run_cli({"restart", (dir / "missing.h5").string()}, dir), "missing.h5");
}

// A double as fmt's "{}" prints it: the shortest text that reads back to it.
std::string shortest(double value) {
    char text[64];
    const auto end = std::to_chars(text, text + sizeof text, value).ptr;
    return std::string(text, end);
}

TEST(CliRun, RestartDefaultsToTheOriginalStemAndContinuesTheBudget) {
    const fs::path dir = scratch("restart_default");
    const fs::path case_path = write_text(dir / "c.toml", small_case("[run]\nt_end = 0.2\noutput_interval = 0.1\n"));
    ASSERT_EQ(run_cli({"run", case_path.string(), "--output", (dir / "o.h5").string(), "--quiet"}, dir).status, 0);
    const CheckpointData saved = read_checkpoint((dir / "o.checkpoint.h5").string());
    EXPECT_NEAR(saved.time, 0.2, 1e-12);
    // Not quiet: stderr is no terminal, so progress is one line per frame.
    const Outcome restart = run_cli({"restart", (dir / "o.checkpoint.h5").string(), "--t-end", "0.4"}, dir);
    ASSERT_EQ(restart.status, 0) << restart.err;
    // The wording is restart's, its progress counts on from the checkpoint's step, and the
    // budget says which numbers are totals since the first start and which since the restart.
    EXPECT_EQ(restart.out.find("mesotherm run:"), std::string::npos) << restart.out;
    const std::string resumed = "(continued from t = " + shortest(saved.time) + ", step " + std::to_string(saved.step);
    EXPECT_EQ(restart.out.rfind("mesotherm restart: finished at t = 0.4 " + resumed + "): 3 frames in ", 0), 0u)
        << restart.out;
    EXPECT_NE(restart.err.find("  steps " + std::to_string(saved.step) + "  frames 1"), std::string::npos)
        << restart.err;
    EXPECT_GT(saved.step, 0);
    const std::size_t totals = restart.out.find(" totals since the first start");
    const std::size_t changes = restart.out.find(" changes since the restart at t = " + shortest(saved.time) + "\n");
    ASSERT_NE(totals, std::string::npos) << restart.out;
    ASSERT_NE(changes, std::string::npos) << restart.out;
    EXPECT_LT(totals, restart.out.find("dissipated (into heat)"));
    EXPECT_LT(restart.out.find("external work"), changes);
    EXPECT_LT(changes, restart.out.find("H(t) - H(restart)"));
    EXPECT_NE(restart.out.find("supplied since restart"), std::string::npos);
    EXPECT_EQ(restart.out.find("H(start)"), std::string::npos);
    const H5mdReader reader((dir / "o-restart.h5").string());
    EXPECT_EQ(reader.frame_count(), 3);
    EXPECT_NEAR(reader.times().front(), 0.2, 1e-12);
    EXPECT_NEAR(reader.times().back(), 0.4, 1e-12);
    EXPECT_TRUE(fs::exists(dir / "o-restart.checkpoint.h5"));
    // The dissipated energy continues from the checkpoint's instead of restarting at 0.
    const H5mdObservable dissipated = reader.observable("dissipated_energy");
    EXPECT_NEAR(dissipated.values.front(), saved.extra.at("dissipated"), 1e-12);
    EXPECT_GT(dissipated.values.back(), dissipated.values.front());
    // info reads checkpoints too.
    const Outcome info = run_cli({"info", (dir / "o.checkpoint.h5").string()}, dir);
    ASSERT_EQ(info.status, 0) << info.err;
    EXPECT_NE(info.out.find("frames        1"), std::string::npos) << info.out;
    EXPECT_EQ(info.out.find("did not finish"), std::string::npos) << info.out;
    EXPECT_EQ(info.out.find("none yet"), std::string::npos) << info.out;
    char checkpoint_line[128];
    std::snprintf(checkpoint_line, sizeof checkpoint_line, "checkpoint    t = %.10g, step %lld: continue with",
                  saved.time, static_cast<long long>(saved.step));
    EXPECT_NE(info.out.find(checkpoint_line), std::string::npos) << info.out;
    expect_bad_input(run_cli({"info", (dir / "nothing.h5").string()}, dir), "nothing.h5");
}

TEST(CliRun, SolverFailureIsOneLineWithExitOneAndKeepsTheFrames) {
    const fs::path dir = scratch("solver_failure");
    // Two internal steps per progress point are far too few at this tolerance.
    const fs::path case_path =
        write_text(dir / "c.toml", "[system]\ncells = [3, 2]\nboundary = [\"free\", \"free\"]\n"
                                   "thermal_velocity = {temperature = 0.2}\n\n"
                                   "[integrator]\nrtol = 1e-10\nmax_steps = 2\n\n[run]\nt_end = 5\noutput_interval = 1\n");
    const fs::path output = dir / "o.h5";
    const Outcome outcome = run_cli({"run", case_path.string(), "--output", output.string(), "--quiet"}, dir);
    EXPECT_EQ(outcome.status, 1) << outcome.err;
    EXPECT_EQ(outcome.err.rfind("mesotherm: error: run failed: ", 0), 0u) << outcome.err;
    EXPECT_EQ(std::count(outcome.err.begin(), outcome.err.end(), '\n'), 1) << outcome.err;
    EXPECT_NE(outcome.err.find("t ="), std::string::npos) << "names the time: " << outcome.err;
    EXPECT_GE(H5mdReader(output.string()).frame_count(), 1);
    // Its checkpoint restarts into the same failure, reported as restart's.
    const Outcome again = run_cli({"restart", (dir / "o.checkpoint.h5").string(), "--quiet"}, dir);
    EXPECT_EQ(again.status, 1) << again.err;
    EXPECT_EQ(again.err.rfind("mesotherm: error: restart failed: ", 0), 0u) << again.err;
    EXPECT_EQ(std::count(again.err.begin(), again.err.end(), '\n'), 1) << again.err;
}

// ---- check ---------------------------------------------------------------------------------

TEST(CliCheck, JsonHasEveryBlockAndAMaximumWithinTolerance) {
    const fs::path dir = scratch("check");
    const fs::path case_path = write_text(dir / "c.toml", small_case());
    const Outcome outcome = run_cli({"check", case_path.string(), "--json", "--perturb", "0.05"}, dir);
    EXPECT_EQ(outcome.status, 0) << outcome.out << outcome.err;
    const std::regex shape(R"re(^\{"blocks": \{("[a-zA-Z_.]+": [-+0-9.eE]+(, )?)+\}, "max": ([-+0-9.eE]+)\}\n$)re");
    std::smatch match;
    ASSERT_TRUE(std::regex_match(outcome.out, match, shape)) << outcome.out;
    EXPECT_LE(std::stod(match[3]), 1e-5);
    for (const char* block : {"\"x_v\"", "\"v_x\"", "\"v_v\"", "\"T_T\"", "\"T_v\""})
        EXPECT_NE(outcome.out.find(block), std::string::npos) << block << " in " << outcome.out;

    const Outcome imex = run_cli({"check", case_path.string(), "--json", "--set", "integrator.method=arkode-imex"}, dir);
    EXPECT_EQ(imex.status, 0) << imex.out << imex.err;
    EXPECT_NE(imex.out.find("\"explicit.v_x\""), std::string::npos) << imex.out;
    EXPECT_NE(imex.out.find("\"implicit.v_v\""), std::string::npos) << imex.out;

    expect_bad_input(run_cli({"check", case_path.string(), "--perturb", "-1"}, dir), "--perturb");
}

}  // namespace
