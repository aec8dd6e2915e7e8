// A stop the run's thread cannot answer (it is inside one long, uninterruptible call such as a
// sparse factorisation) is answered by the watchdog: after the grace period it writes the
// checkpoint of the last completed step, finishes the file and hands over to the host's
// on_unanswered_stop, which ends the process.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/checkpoint.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/run.hpp"
#include "run/stop_watchdog.hpp"
#include "support/test_files.hpp"

namespace mesotherm {
namespace {

namespace fs = std::filesystem;

bool eventually(const std::atomic<bool>& value, double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!value.load() && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return value.load();
}

TEST(StopWatchdog, TakesOverAStopNobodyAnswers) {
    std::atomic<bool> stop{false}, taken_over{false};
    StopArbiter arbiter;
    {
        const StopWatchdog watchdog(stop, 0.05, arbiter, [&] { taken_over = true; });
        stop = true;
        EXPECT_TRUE(eventually(taken_over, 30.0));
    }
    EXPECT_FALSE(arbiter.claim_for_run()) << "the ending belongs to the watchdog";
}

TEST(StopWatchdog, LeavesAStopTheRunAnswersInTimeAlone) {
    std::atomic<bool> stop{false}, taken_over{false};
    StopArbiter arbiter;
    {
        const StopWatchdog watchdog(stop, 1e6, arbiter, [&] { taken_over = true; });
        stop = true;
        // 100 ms, five of its 20 ms polls, for the watchdog to see the flag and start its grace
        // period. Not a margin that can fail the test: had it not looked yet, the test would
        // check less (the grace of 1e6 s never ends either way).
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        EXPECT_TRUE(arbiter.claim_for_run());
    }
    EXPECT_FALSE(taken_over.load());
    EXPECT_FALSE(arbiter.claim_for_watchdog());
}

TEST(StopWatchdog, NeverActsWithoutAStop) {
    std::atomic<bool> stop{false}, taken_over{false};
    StopArbiter arbiter;
    {
        // No grace at all, and alive for 0.5 s: 25 of its 20 ms looks at the flag, each of
        // which would have been a take-over if it acted on anything but a raised flag.
        const StopWatchdog watchdog(stop, 0.0, arbiter, [&] { taken_over = true; });
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        EXPECT_FALSE(taken_over.load()) << "the watchdog acted while it was running";
    }
    EXPECT_FALSE(taken_over.load());
    EXPECT_TRUE(arbiter.claim_for_run()) << "the ending is still the run's";
}

/// A host term standing for an uninterruptible library call: on its armed evaluation it raises
/// the stop flag (the signal arrives) and then does not return for a long time.
class StuckTerm final : public Term {
public:
    StuckTerm(std::atomic<bool>& stop, int stuck_at) : stop_(stop), stuck_at_(stuck_at) {}
    const char* name() const override { return "stuck"; }
    TermParts parts() const override {
        TermParts p;
        p.force = SplitPart::Explicit;
        return p;
    }
    void evaluate(const TermState&, TermOutputs&) override {
        if (++evaluations_ != stuck_at_) return;
        stop_ = true;
        std::this_thread::sleep_for(std::chrono::seconds(60));
    }
    void add_jacobian(const TermState&, JacobianSink&) override {}
    void apply_jacobian(const TermState&, const TermDirection&, TermOutputs&) override {}

private:
    std::atomic<bool>& stop_;
    int stuck_at_;
    int evaluations_ = 0;
};

/// In the death test's child: a run whose thread gets stuck; the hook reports and exits 143.
void run_until_stuck(const fs::path& output) {
    const Case c = load_case(std::string(MESOTHERM_SOURCE_DIR) + "/examples/melting-slab.toml",
                             {"run.t_end=100", "run.output_interval=0.01", "run.output=\"" + output.string() + "\"",
                              "integrator.method=\"verlet\"", "integrator.dt=0.002"});
    Simulation simulation(build_system(c), c.model, c.integrator);
    std::atomic<bool> stop{false};
    simulation.model().add_term(std::make_unique<StuckTerm>(stop, 40));
    const Vector y0 = simulation.model().initial_state();
    simulation.restart(0.0, y0.data());
    RunHooks hooks;
    hooks.stop_requested = &stop;
    hooks.stop_grace_seconds = 0.2;
    hooks.on_unanswered_stop = [](const RunResult& ended, const std::string& error) {
        std::cerr << "taken over at t = " << ended.time << ", frames " << ended.frames << ", error '" << error
                  << "'" << std::endl;
        std::_Exit(143);
    };
    run_simulation(simulation, c.run, c.run_text, hooks);
    std::cerr << "the run returned" << std::endl;
    std::_Exit(0);
}

TEST(StopWatchdogDeathTest, AStuckRunIsCheckpointedAndFinishedWithoutWaitingForTheCall) {
    const fs::path output = testing::process_scratch("mesotherm_watchdog_") / "stuck.h5";
    // Stuck for 60 s: a watchdog that waited for the call would be seen as "the run returned".
    EXPECT_EXIT(run_until_stuck(output), ::testing::ExitedWithCode(143), "taken over at t = [0-9.e-]+, frames [1-9][0-9]*, error ''");
    const H5mdReader reader(output.string());
    EXPECT_GE(reader.frame_count(), 2);
    EXPECT_FALSE(reader.solver_statistics().empty()) << "the watchdog finishes the file";
    const CheckpointData saved = read_checkpoint(fs::path(output).replace_extension(".checkpoint.h5").string());
    EXPECT_GE(saved.time, reader.times().back()) << "the checkpoint is the last completed step";
    EXPECT_LT(saved.time, 0.2);
    EXPECT_TRUE(saved.x.allFinite() && saved.v.allFinite() && saved.T.allFinite());
    EXPECT_FALSE(fs::exists(output.string() + ".lock")) << "the lock file goes with the run";
}

#if defined(MESOTHERM_CLI_PATH) && defined(MESOTHERM_STUCK_FACTORISATION_SHIM)
// ---- the `mesotherm` program end to end (src/cli/run_command.cpp) ---------------------------
//
// The real CLI runs a case with KLU; the preloaded tests/shims/stuck_factorisation.c makes its
// 20th factorisation a call that never returns (the test's stand-in for the minute-long first
// factorisation at 1e4 particles); measured, that is at t = 0.04, after 8 frames. The signal
// handler, the hook the CLI installs, the watchdog, the checkpoint, the finished file, the
// message and the exit status are all the program's own.

struct SignalCase {
    int signal;
    int status;
    const char* name;
};

class StopWatchdogCli : public ::testing::TestWithParam<SignalCase> {};

TEST_P(StopWatchdogCli, AStopInsideAFactorisationIsAnsweredByTheWatchdogOfMesothermRun) {
    const fs::path dir = testing::process_scratch("mesotherm_watchdog_") / (std::string("cli_") + GetParam().name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path case_path = dir / "c.toml", output = dir / "o.h5", marker = dir / "stuck";
    std::ofstream(case_path) << "[system]\ncells = [4, 3]\nboundary = [\"free\", \"free\"]\ntemperature = 0.2\n"
                                "thermal_velocity = {temperature = 0.05, seed = 3}\n\n"
                                "[dissipation]\neta = 0.5\nzeta = 0.5\n\n[heat]\nconductivity = 0.5\n\n"
                                "[integrator]\nlinear_solver = \"klu\"\nrtol = 1e-8\n\n"
                                "[run]\nt_end = 1000\noutput_interval = 0.005\n";
    std::vector<std::string> environment;
    for (char** e = environ; *e != nullptr; ++e) {
        const std::string entry = *e;
        if (entry.rfind("ASAN_OPTIONS=", 0) != 0 && entry.rfind("LD_PRELOAD=", 0) != 0) environment.push_back(entry);
    }
    const char* asan = std::getenv("ASAN_OPTIONS");
    // The preloaded shim comes before libasan in the sanitized build; ASan must accept that.
    environment.push_back(std::string("ASAN_OPTIONS=") + (asan ? std::string(asan) + ":" : "") +
                          "verify_asan_link_order=0");
    environment.push_back(std::string("LD_PRELOAD=") + MESOTHERM_STUCK_FACTORISATION_SHIM);
    environment.push_back("MESOTHERM_STUCK_AT_CALL=20");
    environment.push_back("MESOTHERM_STUCK_MARKER=" + marker.string());
    std::vector<std::string> words = {MESOTHERM_CLI_PATH, "run", case_path.string(), "--output", output.string(),
                                      "--quiet"};

    const std::string err_path = (dir / "stderr").string();
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int err_fd = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int null_fd = ::open("/dev/null", O_WRONLY);
        ::dup2(null_fd, 1);
        ::dup2(err_fd, 2);
        std::vector<char*> argv, envp;
        for (std::string& word : words) argv.push_back(word.data());
        for (std::string& entry : environment) envp.push_back(entry.data());
        argv.push_back(nullptr);
        envp.push_back(nullptr);
        ::execve(argv[0], argv.data(), envp.data());
        ::_exit(127);
    }
    int raw = 0;
    const auto wait_until = [&](double seconds, const auto& done) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        while (!done() && std::chrono::steady_clock::now() < until)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        return done();
    };
    bool ended = false;
    const auto has_ended = [&] { return ended || (ended = ::waitpid(pid, &raw, WNOHANG) == pid); };
    const bool stuck = wait_until(120.0, [&] { return has_ended() || fs::exists(marker); });
    if (!stuck || ended) {
        if (!ended) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &raw, 0);
        }
        FAIL() << "the run never reached its 20th factorisation: " << testing::slurp(err_path);
    }
    ::kill(pid, GetParam().signal);
    // The watchdog acts 0.5 s after the signal (stop_grace_seconds); a 60 s bound only keeps a
    // broken hand-over (the run would wait inside the call forever) from hanging the suite.
    if (!wait_until(60.0, has_ended)) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &raw, 0);
        FAIL() << "mesotherm run was still inside the call 60 s after " << GetParam().name << ": "
               << testing::slurp(err_path);
    }
    const std::string err = testing::slurp(err_path);
    ASSERT_TRUE(WIFEXITED(raw)) << "ended by signal " << (WIFSIGNALED(raw) ? WTERMSIG(raw) : 0) << ": " << err;
    EXPECT_EQ(WEXITSTATUS(raw), GetParam().status) << err;
    const std::string checkpoint = fs::path(output).replace_extension(".checkpoint.h5").string();
    EXPECT_EQ(err.rfind(std::string("mesotherm: stopped by ") + GetParam().name + " at t = ", 0), 0u) << err;
    EXPECT_NE(err.find("(the last completed step; the solver was inside one long call); continue with: "
                       "mesotherm restart " + checkpoint + "\n"),
              std::string::npos)
        << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "one line: " << err;

    const H5mdReader reader(output.string());
    EXPECT_GE(reader.frame_count(), 2);
    EXPECT_FALSE(reader.solver_statistics().empty()) << "the watchdog finishes the file";
    const CheckpointData saved = read_checkpoint(checkpoint);
    EXPECT_GE(saved.time, reader.times().back()) << "the checkpoint is the last completed step";
    EXPECT_GT(saved.step, 0);
    EXPECT_TRUE(saved.x.allFinite() && saved.v.allFinite() && saved.T.allFinite());
    std::ostringstream time_text;  // as the CLI prints it (a stream's default format)
    time_text << saved.time;
    EXPECT_NE(err.find("at t = " + time_text.str() + " ("), std::string::npos)
        << "the message names the checkpoint's time " << saved.time << ": " << err;
    EXPECT_FALSE(fs::exists(output.string() + ".lock")) << "the lock file goes with the run";
}

INSTANTIATE_TEST_SUITE_P(TermAndInt, StopWatchdogCli,
                         ::testing::Values(SignalCase{SIGTERM, 143, "SIGTERM"}, SignalCase{SIGINT, 130, "SIGINT"}),
                         [](const auto& info) { return std::string(info.param.name); });
#endif

}  // namespace
}  // namespace mesotherm
