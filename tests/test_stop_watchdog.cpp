// A stop the run's thread cannot answer (it is inside one long, uninterruptible call such as a
// sparse factorisation) is answered by the watchdog: after the grace period it writes the
// checkpoint of the last completed step, finishes the file and hands over to the host's
// on_unanswered_stop, which ends the process.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/checkpoint.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/run.hpp"
#include "stop_watchdog.hpp"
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
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        EXPECT_TRUE(arbiter.claim_for_run());
    }
    EXPECT_FALSE(taken_over.load());
    EXPECT_FALSE(arbiter.claim_for_watchdog());
}

TEST(StopWatchdog, NeverActsWithoutAStop) {
    std::atomic<bool> stop{false}, taken_over{false};
    StopArbiter arbiter;
    { const StopWatchdog watchdog(stop, 0.0, arbiter, [&] { taken_over = true; }); }
    EXPECT_FALSE(taken_over.load());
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

}  // namespace
}  // namespace mesotherm
