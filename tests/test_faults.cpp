// Faults a run meets on a shared machine, end to end through the `mesotherm` program: a full
// disk, the output directory removed or made read-only mid-run, blow-ups (Verlet above its
// stability limit, a particle flying far out of the box, a solver failing repeatedly),
// SIGTERM and SIGINT, and two runs writing the same output file.
//
// The contract each time: exit status 1 (128 + signal for a stop), one line on stderr naming
// the cause, the H5MD file readable with the frames before, and a checkpoint that restarts.
#include <fcntl.h>
#include <grp.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <sstream>
#include <iostream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_files.hpp"

#include "run/blow_up_detector.hpp"  // runaway_box_lengths
#include "mesotherm/error.hpp"
#include "mesotherm/io/checkpoint.hpp"
#include "mesotherm/io/h5md_reader.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mesotherm;
using mesotherm::testing::slurp;

constexpr uid_t nobody = 65534;

struct Outcome {
    int status = -1;
    std::string out;
    std::string err;
};

fs::path scratch_root() { return mesotherm::testing::process_scratch("mesotherm_faults_"); }

fs::path scratch(const std::string& name) {
    const fs::path dir = scratch_root() / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::permissions(scratch_root(), fs::perms::all);  // a run as nobody must reach its directory
    return dir;
}

fs::path write_text(const fs::path& path, const std::string& text) {
    std::ofstream file(path);
    file << text;
    return path;
}

// Starts @p program (the CLI) with @p args, stdout and stderr into @p dir; as user nobody when
// @p as_nobody.
pid_t spawn_cli(const std::vector<std::string>& args, const fs::path& dir, bool as_nobody = false,
                const std::string& tag = "", const std::string& program = MESOTHERM_CLI_PATH) {
    const std::string out = (dir / ("stdout" + tag)).string(), err = (dir / ("stderr" + tag)).string();
    std::vector<std::string> words = {program};
    words.insert(words.end(), args.begin(), args.end());
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
        const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
        ::dup2(out_fd, 1);
        ::dup2(err_fd, 2);
        if (as_nobody && (::setgroups(0, nullptr) != 0 || ::setgid(nobody) != 0 || ::setuid(nobody) != 0)) {
            std::fprintf(stderr, "test_faults: cannot become user nobody: %s\n", std::strerror(errno));
            ::_exit(126);
        }
        std::vector<char*> argv;
        for (std::string& word : words) argv.push_back(word.data());
        argv.push_back(nullptr);
        ::execv(argv[0], argv.data());
        std::fprintf(stderr, "test_faults: cannot execute %s%s: %s\n", argv[0], as_nobody ? " as user nobody" : "",
                     std::strerror(errno));
        ::_exit(127);
    }
    return pid;
}

// True once @p pid has ended; the child is left unreaped for finish().
bool has_ended(pid_t pid) {
    siginfo_t info{};
    return ::waitid(P_PID, pid, &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid;
}

// Whether user nobody can run @p program: every directory above it searchable, the file executable.
bool nobody_can_execute(const fs::path& program) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        if (::setgroups(0, nullptr) != 0 || ::setgid(nobody) != 0 || ::setuid(nobody) != 0) ::_exit(2);
        ::_exit(::access(program.c_str(), X_OK) == 0 ? 0 : 1);
    }
    int raw = 0;
    ::waitpid(pid, &raw, 0);
    return WIFEXITED(raw) && WEXITSTATUS(raw) == 0;
}

// Kills a child still running when a test ends early, so no run outlives its test.
struct ChildGuard {
    pid_t pid;
    ~ChildGuard() {
        if (pid > 0 && ::waitpid(pid, nullptr, WNOHANG) == 0) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, nullptr, 0);
        }
    }
};

// Waits for @p pid (at most @p seconds, then kills it); its status and output.
Outcome finish(pid_t pid, const fs::path& dir, double seconds = 300.0, const std::string& tag = "") {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    int raw = 0;
    while (::waitpid(pid, &raw, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() > until) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &raw, 0);
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    Outcome outcome;
    outcome.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    outcome.out = slurp(dir / ("stdout" + tag));
    outcome.err = slurp(dir / ("stderr" + tag));
    return outcome;
}

Outcome run_cli(const std::vector<std::string>& args, const fs::path& dir) { return finish(spawn_cli(args, dir), dir); }

bool wait_for(const std::function<bool()>& condition, double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
        if (condition()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
}

// Frames the (running) writer has committed, 0 while the file cannot be read.
std::int64_t frames_in(const fs::path& output) {
    try {
        return H5mdReader(output.string()).frame_count();
    } catch (const Error&) {
        return 0;
    }
}

// A 2D free-surface crystal of cells[0] x cells[1] cells, damped and conducting.
std::string crystal_case(const std::string& cells, const std::string& integrator, const std::string& run) {
    return "[system]\ncells = " + cells + "\nboundary = [\"free\", \"free\"]\ntemperature = 0.2\n"
           "thermal_velocity = {temperature = 0.05, seed = 3}\n\n"
           "[potential]\nmixing = \"linear\"\n\n[dissipation]\neta = 0.5\nzeta = 0.5\n\n"
           "[heat]\nconductivity = 0.5\n\n[integrator]\n" + integrator + "\n\n[run]\n" + run + "\n";
}

// The one-line error contract of a failed run.
void expect_one_line_failure(const Outcome& outcome, const std::string& cause) {
    EXPECT_EQ(outcome.status, 1) << outcome.err;
    EXPECT_EQ(outcome.err.rfind("mesotherm: error: ", 0), 0u) << outcome.err;
    EXPECT_EQ(std::count(outcome.err.begin(), outcome.err.end(), '\n'), 1) << "one line: " << outcome.err;
    EXPECT_NE(outcome.err.find(cause), std::string::npos) << "expected '" << cause << "' in " << outcome.err;
    EXPECT_EQ(outcome.err.find("HDF5"), std::string::npos) << "no HDF5 diagnostics: " << outcome.err;
}

// Frames readable, times increasing, states finite.
void expect_readable_frames(const fs::path& output, std::int64_t at_least) {
    const H5mdReader reader(output.string());
    EXPECT_GE(reader.frame_count(), at_least);
    const auto times = reader.times();
    EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
    if (reader.frame_count() > 0) EXPECT_TRUE(reader.read_frame(-1).positions.allFinite());
}

// The checkpoint reads and `mesotherm restart` continues from it for a short while.
CheckpointData expect_restartable(const fs::path& checkpoint, const fs::path& dir) {
    const CheckpointData saved = read_checkpoint(checkpoint.string());
    EXPECT_TRUE(saved.x.allFinite() && saved.v.allFinite() && saved.T.allFinite());
    const fs::path restarted = dir / "restarted.h5";
    const Outcome restart = run_cli({"restart", checkpoint.string(), "--t-end", std::to_string(saved.time + 0.05),
                                     "--output", restarted.string(), "--quiet"},
                                    dir);
    EXPECT_EQ(restart.status, 0) << restart.err;
    EXPECT_GE(frames_in(restarted), 2);
    return saved;
}

// ---- disk and directory faults --------------------------------------------------------------

// Mounts a tmpfs of @p size at @p path for the test's lifetime.
struct SmallDisk {
    fs::path path;
    bool mounted = false;
    SmallDisk(const fs::path& at, const std::string& size) : path(at) {
        fs::create_directories(path);
        mounted = ::mount("tmpfs", path.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
    }
    ~SmallDisk() {
        if (mounted) ::umount2(path.c_str(), MNT_DETACH);
    }
};

TEST(Faults, FullDiskStopsWithOneLineAndKeepsTheFramesAndTheLastCheckpoint) {
    if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root (CI runs as root)";
    const fs::path dir = scratch("full_disk");
    const SmallDisk disk(dir / "disk", "1m");
    ASSERT_TRUE(disk.mounted) << "mount -t tmpfs failed: " << std::strerror(errno);
    const fs::path case_path = write_text(
        dir / "c.toml", crystal_case("[10, 8]", "rtol = 1e-5", "t_end = 1000\noutput_interval = 0.02\ncheckpoint_interval = 0.1"));
    const fs::path output = disk.path / "o.h5";
    const Outcome outcome = run_cli({"run", case_path.string(), "--output", output.string(), "--quiet"}, dir);
    expect_one_line_failure(outcome, "No space left on device");
    expect_readable_frames(output, 5);
    const CheckpointData saved = expect_restartable(disk.path / "o.checkpoint.h5", dir);
    EXPECT_GT(saved.time, 0.0);
    EXPECT_LE(saved.time, H5mdReader(output.string()).times().back() + 1e-12);
}

TEST(Faults, OutputDirectoryRemovedMidRunStopsWithOneLine) {
    const fs::path dir = scratch("removed");
    const fs::path case_path = write_text(
        dir / "c.toml", crystal_case("[4, 3]", "rtol = 1e-6", "t_end = 1000\noutput_interval = 0.02\ncheckpoint_interval = 0.1"));
    const fs::path out_dir = dir / "out";
    fs::create_directories(out_dir);
    const fs::path output = out_dir / "o.h5";
    const pid_t pid = spawn_cli({"run", case_path.string(), "--output", output.string(), "--quiet"}, dir);
    const ChildGuard guard{pid};
    ASSERT_TRUE(wait_for([&] { return fs::exists(out_dir / "o.checkpoint.h5") && frames_in(output) >= 3; }, 120.0));
    // Renamed first: the path is gone at once, whatever the run creates meanwhile.
    fs::rename(out_dir, dir / "gone");
    fs::remove_all(dir / "gone");
    const Outcome outcome = finish(pid, dir, 60.0);
    expect_one_line_failure(outcome, "o.h5");
    EXPECT_TRUE(outcome.err.find("disappeared") != std::string::npos ||
                outcome.err.find("No such file or directory") != std::string::npos)
        << outcome.err;
}

// The CLI as user nobody can start it: the build's own executable when nobody can reach it,
// otherwise a copy in this process's scratch directory (a checkout inside a directory of mode
// 0700, such as root's home or a `mktemp -d` folder, is out of nobody's reach). The CLI needs
// no file of the build tree at run time (system libraries only). Empty when neither works.
std::string cli_nobody_can_run() {
    if (nobody_can_execute(MESOTHERM_CLI_PATH)) return MESOTHERM_CLI_PATH;
    const fs::path copy = scratch("nobody_bin") / "mesotherm";
    std::error_code error;
    fs::copy_file(MESOTHERM_CLI_PATH, copy, fs::copy_options::overwrite_existing, error);
    if (error) return {};
    fs::permissions(copy, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
    return nobody_can_execute(copy) ? copy.string() : std::string();
}

TEST(Faults, OutputDirectoryMadeReadOnlyMidRunKeepsTheFramesAndTheLastCheckpoint) {
    // Root ignores permissions, so as root the run itself is started as user nobody.
    const bool as_nobody = ::geteuid() == 0;
    const std::string program = as_nobody ? cli_nobody_can_run() : std::string(MESOTHERM_CLI_PATH);
    if (program.empty())
        GTEST_SKIP() << "user nobody can reach neither " << MESOTHERM_CLI_PATH << " nor a copy of it in "
                     << scratch_root() << " (the test's temporary directory, " << ::testing::TempDir()
                     << ", lies where nobody cannot go: set TEST_TMPDIR to a directory such as /tmp); "
                        "as root this test needs an unprivileged user to meet the read-only directory";
    const fs::path dir = scratch("read_only");
    const fs::path case_path = write_text(
        dir / "c.toml", crystal_case("[4, 3]", "rtol = 1e-6", "t_end = 1000\noutput_interval = 0.02\ncheckpoint_interval = 0.1"));
    const fs::path out_dir = dir / "out";
    fs::create_directories(out_dir);
    if (as_nobody) {
        ASSERT_EQ(::chown(dir.c_str(), nobody, nobody), 0);
        ASSERT_EQ(::chown(out_dir.c_str(), nobody, nobody), 0);
    }
    const fs::path output = out_dir / "o.h5";
    const pid_t pid =
        spawn_cli({"run", case_path.string(), "--output", output.string(), "--quiet"}, dir, as_nobody, "", program);
    const ChildGuard guard{pid};
    ASSERT_TRUE(wait_for(
        [&] { return has_ended(pid) || (fs::exists(out_dir / "o.checkpoint.h5") && frames_in(output) >= 3); }, 120.0))
        << "no checkpoint and 3 frames within 120 s: " << slurp(dir / "stderr");
    ASSERT_FALSE(has_ended(pid)) << "the run (" << program << (as_nobody ? ", as user nobody" : "")
                                 << ") ended before the directory was made read-only: " << finish(pid, dir).err;
    fs::permissions(out_dir, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                 fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
    const Outcome outcome = finish(pid, dir, 60.0);
    fs::permissions(out_dir, fs::perms::owner_all, fs::perm_options::add);
    expect_one_line_failure(outcome, "Permission denied");
    expect_readable_frames(output, 3);
    expect_restartable(out_dir / "o.checkpoint.h5", dir);
}

// ---- blow-ups -------------------------------------------------------------------------------

// @p t as the run's messages print it (fmt's shortest round trip, as std::to_chars).
std::string fmt_time(double t) {
    std::ostringstream text;
    text << std::setprecision(17) << t;
    std::string s = text.str();
    // Shortest form that reads back the same.
    for (int digits = 1; digits <= 17; ++digits) {
        std::ostringstream shorter;
        shorter << std::setprecision(digits) << t;
        if (std::stod(shorter.str()) == t) return shorter.str();
    }
    return s;
}

// The step of the last good state a failed run names: "the last good state (t = T0, step S0) is
// checkpointed in ..." (src/run/run.cpp adds it to every failure); -1 when the message lacks it.
long last_good_step(const std::string& message) {
    std::smatch match;
    if (!std::regex_search(message, match, std::regex(R"(the last good state \(t = \S+, step (\d+)\) is checkpointed)")))
        return -1;
    return std::stol(match[1]);
}

TEST(Faults, VerletAboveItsStabilityLimitIsABlowUpWithACheckpointOfTheLastGoodState) {
    const fs::path dir = scratch("verlet");
    // dt = 1 is about eight times the stability limit of the LJ bonds (h omega < 2).
    const fs::path case_path = write_text(
        dir / "c.toml", crystal_case("[4, 3]", "method = \"verlet\"\ndt = 1.0", "t_end = 1000\noutput_interval = 10"));
    const fs::path output = dir / "o.h5";
    const Outcome outcome = run_cli({"run", case_path.string(), "--output", output.string(), "--quiet"}, dir);
    expect_one_line_failure(outcome, "t =");
    EXPECT_TRUE(outcome.err.find("blow-up") != std::string::npos || outcome.err.find("not finite") != std::string::npos)
        << outcome.err;
    EXPECT_NE(outcome.err.find("checkpointed in"), std::string::npos) << outcome.err;
    // Caught within a few steps. Measured: at the first step (the last good state is step 0), by
    // the model's check that no particle moves more than half the neighbour skin within a step.
    const long step = last_good_step(outcome.err);
    ASSERT_GE(step, 0) << "the message names no step of the last good state: " << outcome.err;
    EXPECT_LT(step, 5) << "the blow-up is caught at step " << step + 1 << ", expected within 5: " << outcome.err;
    expect_readable_frames(output, 1);
    const CheckpointData saved = read_checkpoint((dir / "o.checkpoint.h5").string());
    EXPECT_TRUE(saved.x.allFinite() && saved.v.allFinite() && saved.T.allFinite());
    EXPECT_LT(saved.time, 1000.0);
}

TEST(Faults, ParticleFlyingFarOutOfTheBoxIsANamedBlowUp) {
    const fs::path dir = scratch("runaway");
    // One corner particle held at a speed that takes it out of the box in a fraction of a time unit.
    const std::string text = crystal_case("[4, 3]", "rtol = 1e-6", "t_end = 100\noutput_interval = 0.01") +
                             "\n[[group]]\nname = \"bullet\"\nregion = {lo = [-inf, 2.5]}\nvelocity = [0.0, 1000.0]\n";
    const fs::path case_path = write_text(dir / "c.toml", text);
    const fs::path output = dir / "o.h5";
    const Outcome outcome = run_cli({"run", case_path.string(), "--output", output.string(), "--quiet"}, dir);
    expect_one_line_failure(outcome, "flew out of the box");
    EXPECT_NE(outcome.err.find("blow-up at t ="), std::string::npos) << outcome.err;
    EXPECT_NE(outcome.err.find("free axis y"), std::string::npos) << outcome.err;
    expect_readable_frames(output, 1);
    const CheckpointData saved = read_checkpoint((dir / "o.checkpoint.h5").string());
    EXPECT_LT(saved.time, 0.1);
    EXPECT_TRUE(saved.x.allFinite());
    // The checkpoint holds the last state the detector passed, so it lies within the detector's
    // margin: a detector that looked late (or not at every step) would have passed, and
    // checkpointed, states of the bullet already beyond it.
    const double margin = BlowUpDetector::runaway_box_lengths * saved.box.length(1);
    EXPECT_LE(saved.x.row(1).maxCoeff(), saved.box.hi[1] + margin)
        << "the last good state already has a particle beyond the margin: the runaway was noticed late";
}

TEST(Faults, SolverFailingRepeatedlyNamesTheCauseAndCheckpointsTheLastGoodStep) {
    const fs::path dir = scratch("solver");
    const fs::path case_path = write_text(
        dir / "c.toml", crystal_case("[3, 2]", "rtol = 1e-10\nmax_steps = 2", "t_end = 5\noutput_interval = 1"));
    const fs::path output = dir / "o.h5";
    const Outcome outcome = run_cli({"run", case_path.string(), "--output", output.string(), "--quiet"}, dir);
    expect_one_line_failure(outcome, "too much work");
    EXPECT_NE(outcome.err.find("checkpointed in"), std::string::npos) << outcome.err;
    expect_readable_frames(output, 1);
    // (Restarting would fail the same way: max_steps = 2 is part of the case.)
    const CheckpointData saved = read_checkpoint((dir / "o.checkpoint.h5").string());
    EXPECT_TRUE(saved.x.allFinite() && saved.v.allFinite() && saved.T.allFinite());
    EXPECT_NE(outcome.err.find("last good state (t = " + fmt_time(saved.time)), std::string::npos) << outcome.err;
}

// ---- signals --------------------------------------------------------------------------------

struct SignalCase {
    int signal;
    int status;
};

class StopSignal : public ::testing::TestWithParam<SignalCase> {};

TEST_P(StopSignal, AnsweredByTheRunAtItsLastCompletedStepWithItsStatusAFinishedFileAndACheckpoint) {
    const fs::path dir = scratch("signal_" + std::to_string(GetParam().signal));
    // 640 particles at a tight tolerance: steps of many evaluations, so the signal arrives in the
    // middle of a step. The only frame before the end is the one at t = 0 (0.5 time units took
    // 4.5 s at load 7, so the next frame, and the run's next look at the flag between its
    // progress points, at t = 250, are hours away). The block preconditioner uses sparse LU: the
    // AMG blocks would start MPI in the first preconditioner setup (MPI_Init_thread, one call of
    // 0.3 s and more under load), and a signal landing there is answered by the stop watchdog.
    const std::string text = "[system]\ncells = [20, 16]\nboundary = [\"periodic\", \"free\"]\ntemperature = 0.3\n"
                             "thermal_velocity = {temperature = 0.3}\n\n[integrator]\nrtol = 1e-8\n"
                             "preconditioner = \"lu\"\n\n[run]\nt_end = 1000\noutput_interval = 1000\n";
    const fs::path case_path = write_text(dir / "c.toml", text);
    const fs::path output = dir / "o.h5";
    const pid_t pid = spawn_cli({"run", case_path.string(), "--output", output.string(), "--quiet"}, dir);
    const ChildGuard guard{pid};
    ASSERT_TRUE(wait_for([&] { return has_ended(pid) || frames_in(output) >= 1; }, 120.0)) << slurp(dir / "stderr");
    ASSERT_FALSE(has_ended(pid)) << "the run ended before the signal: " << finish(pid, dir).err;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // into the first steps
    const auto sent = std::chrono::steady_clock::now();
    ::kill(pid, GetParam().signal);
    const Outcome outcome = finish(pid, dir, 60.0);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    EXPECT_EQ(outcome.status, GetParam().status) << outcome.err;
    // Not a benchmark. Measured from kill to exit, the checkpoint (fsync'ed) and closing the file
    // included: 0.06 to 0.09 s at load 4.5 (docs/hardening.md), 0.2 to 0.8 s at nice 10 beside a
    // load of 3 to 7 (the fsync waits for a disk busy with builds), SANITIZED in the sanitizer
    // tree. The bound, 5 s, is the worst of these with a margin for a loaded CI machine; "within
    // a second" is not asserted, because a loaded disk does not keep it. That the stop does not
    // wait for a step or frame to end is shown by who answered it (below): without the flag in
    // the integrator and the model, only the watchdog would, after its 0.5 s grace. The
    // one-evaluation bound itself is tested without timing in test_faults_integrator (StopFlag.*).
    EXPECT_LT(seconds, 5.0) << "the stop took " << seconds << " s";
    RecordProperty("stop_seconds", std::to_string(seconds));
    std::cerr << "stop took " << seconds << " s\n";
    // Answered by the run's own thread between steps or evaluations (src/run/run.cpp), not by the
    // stop watchdog's take-over after its 0.5 s grace (which would also exit with the status
    // and a checkpoint, but says "the solver was inside one long call" and prints no summary).
    const std::string name = GetParam().signal == SIGTERM ? "SIGTERM" : "SIGINT";
    EXPECT_EQ(outcome.err.rfind("mesotherm: stopped by " + name + " at t = ", 0), 0u) << outcome.err;
    EXPECT_NE(outcome.err.find("; continue with: mesotherm restart " + (dir / "o.checkpoint.h5").string() + "\n"),
              std::string::npos)
        << outcome.err;
    EXPECT_EQ(outcome.err.find("inside one long call"), std::string::npos) << outcome.err;
    EXPECT_NE(outcome.out.find("mesotherm run: stopped at t = "), std::string::npos) << outcome.out;
    const H5mdReader reader(output.string());
    EXPECT_GE(reader.frame_count(), 1);
    EXPECT_FALSE(reader.solver_statistics().empty()) << "a stop finishes the file";
    const CheckpointData saved = read_checkpoint((dir / "o.checkpoint.h5").string());
    EXPECT_GE(saved.time, reader.times().back());
    EXPECT_TRUE(saved.x.allFinite());
}

INSTANTIATE_TEST_SUITE_P(TermAndInt, StopSignal,
                         ::testing::Values(SignalCase{SIGTERM, 143}, SignalCase{SIGINT, 130}),
                         [](const auto& info) { return info.param.signal == SIGTERM ? "SIGTERM" : "SIGINT"; });

// ---- concurrent writers ---------------------------------------------------------------------

TEST(Faults, SecondRunOnTheSameOutputRefusesAtStartAndLeavesTheFirstAlone) {
    const fs::path dir = scratch("two_writers");
    const fs::path case_path =
        write_text(dir / "c.toml", crystal_case("[4, 3]", "rtol = 1e-6", "t_end = 1000\noutput_interval = 0.02"));
    const fs::path output = dir / "o.h5";
    const pid_t first = spawn_cli({"run", case_path.string(), "--output", output.string(), "--quiet"}, dir, false, "1");
    const ChildGuard guard{first};
    ASSERT_TRUE(wait_for([&] { return frames_in(output) >= 2; }, 120.0));
    const pid_t second = spawn_cli({"run", case_path.string(), "--output", output.string(), "--quiet"}, dir, false, "2");
    const Outcome refused = finish(second, dir, 60.0, "2");
    expect_one_line_failure(refused, "is being written by another run");
    // The first run is unharmed: it keeps adding frames and stops cleanly.
    const std::int64_t frames_then = frames_in(output);
    ASSERT_TRUE(wait_for([&] { return frames_in(output) > frames_then; }, 60.0));
    ::kill(first, SIGTERM);
    const Outcome stopped = finish(first, dir, 60.0, "1");
    EXPECT_EQ(stopped.status, 143) << stopped.err;
    expect_readable_frames(output, frames_then + 1);
    EXPECT_FALSE(fs::exists(output.string() + ".lock")) << "the lock file goes with the run";
}

}  // namespace
