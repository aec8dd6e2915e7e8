#pragma once
/// @file run.hpp
/// @brief A whole run: advance a Simulation to t_end, writing H5MD frames, observables and
///        checkpoints, with progress reports and a clean stop on request.

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "mesotherm/io/checkpoint.hpp"
#include "mesotherm/run_options.hpp"
#include "mesotherm/simulation.hpp"

namespace mesotherm {

/// What a progress report sees.
struct RunProgress {
    double start_time = 0.0;         ///< time the run started at
    double time = 0.0;               ///< current time
    double t_end = 0.0;              ///< time the run ends at (RunOptions::t_end)
    std::int64_t steps = 0;          ///< internal steps so far (this run)
    std::int64_t frames = 0;         ///< frames written so far
    double wall_seconds = 0.0;       ///< since the run started
    bool frame_written = false;      ///< this report follows a new frame
    EnergyParts energy;              ///< only filled when frame_written
};

struct RunResult;

/// Optional callbacks and a stop flag (set it from a signal handler: the run then stops
/// within one internal step, abandoning a SUNDIALS step under way at the problem's next
/// evaluation, writes a checkpoint of the last completed step and finishes the file, and
/// returns with interrupted = true).
struct RunHooks {
    std::function<void(const RunProgress&)> on_progress;  ///< called at every progress point; may be empty
    const std::atomic<bool>* stop_requested = nullptr;    ///< checked before each advance; null: never stop
    /// For a program that ends on a stop (a command line tool): called from a second thread
    /// when stop_requested has been raised for stop_grace_seconds without the run answering,
    /// because its thread is inside one long library call that cannot be interrupted (a
    /// sparse factorisation at 1e4 particles takes a minute). By then the checkpoint of the
    /// last completed step is written and the file finished (statistics as of the last frame);
    /// @p result is what run_simulation would have returned, @p error names what failed
    /// (empty: nothing). It must end the process (std::_Exit: the run's thread is still
    /// inside that call); if it returns, the process exits with EXIT_FAILURE.
    /// Empty (the default): the run waits for the call under way, however long it takes.
    std::function<void(const RunResult& result, const std::string& error)> on_unanswered_stop;
    double stop_grace_seconds = 0.5;  ///< see on_unanswered_stop
};

/// Where a run starts: its time is the Simulation's; these continue a restarted run's numbering.
struct RunContinuation {
    std::int64_t first_step = 0;     ///< H5MD step number of the starting state
    /// The cumulative observables (groups' work and heat, mass fluxes) at the start, by name:
    /// observables_from_checkpoint() of the checkpoint continued; empty: they start at 0.
    std::map<std::string, double> observables;
};

/// How a run ended.
struct RunResult {
    bool interrupted = false;        ///< true: stopped early by hooks.stop_requested
    double time = 0.0;               ///< time reached (t_end unless interrupted)
    std::int64_t frames = 0;         ///< frames written to the output file
    std::int64_t total_steps = 0;    ///< H5MD step number of the last state
    IntegratorStats stats;           ///< solver work counters at the end
    EnergyParts initial_energy;      ///< energy at the start of the run
    EnergyParts final_energy;        ///< energy at the end of the run
    EnergyFlows flows;               ///< boundary flows accumulated up to the end
    std::string output;              ///< H5MD file written
    std::string checkpoint;          ///< checkpoint file written (RunOptions::checkpoint_path())
};

/// Runs @p simulation from its current time to options.t_end. Writes a frame at the start,
/// every output_interval and at the end (each flushed as written), the observables
/// kinetic/potential/thermal/total/dissipated energy (and the boundary flows), the case text
/// and solver statistics under /parameters, and checkpoints atomically.
///
/// Every accepted step is checked for a blow-up: a non-finite position, velocity or
/// temperature, or a particle more than BlowUpDetector::runaway_box_lengths (2) box edge
/// lengths beyond the box on a free axis. On a blow-up or a solver failure the run writes a
/// checkpoint of the last good step, finishes the file and throws mesotherm::Error naming
/// the time, the cause and that checkpoint; frames written so far stay valid. An I/O error
/// (a full disk, the output removed) throws mesotherm::Error naming the file and the cause.
/// While it runs, "<output>.lock" holds an flock(): a second run with the same output fails
/// at its start with an Error saying so.
RunResult run_simulation(Simulation& simulation, const RunOptions& options, const std::string& case_text,
                         const RunHooks& hooks = {}, const RunContinuation& continuation = {});

/// The checkpoint of @p simulation now (state, flows, case text), ready for write_checkpoint.
CheckpointData make_checkpoint(const Simulation& simulation, const std::string& case_text, std::int64_t step);

/// Energy flows stored in (and restored from) a checkpoint's extra values.
EnergyFlows flows_from_checkpoint(const CheckpointData& data);

/// The cumulative observables (groups' work and heat, mass fluxes) a checkpoint's extra values
/// keep as `observable:<name>`, by name. Every checkpoint of run_simulation keeps them but the
/// one the stop watchdog writes (RunHooks::on_unanswered_stop: a restart from it starts them at 0).
std::map<std::string, double> observables_from_checkpoint(const CheckpointData& data);

}  // namespace mesotherm
