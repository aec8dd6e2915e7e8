#include "mesotherm/run.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <optional>

#include <fmt/format.h>

#include "run/blow_up_detector.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/io/checkpoint.hpp"
#include "mesotherm/io/h5md_writer.hpp"
#include "mesotherm/observables.hpp"
#include "run/output_lock.hpp"
#include "run/stop_watchdog.hpp"

namespace mesotherm {
namespace {

/// Checkpoint extra values holding the cumulative observables (observables_from_checkpoint).
constexpr const char* checkpoint_observable_prefix = "observable:";

std::map<std::string, double> observables(const EnergyParts& e, const EnergyFlows& f) {
    return {{"kinetic_energy", e.kinetic},     {"potential_energy", e.potential},
            {"thermal_energy", e.thermal},     {"total_energy", e.total()},
            {"dissipated_energy", f.dissipated}, {"reservoir_heat", f.reservoir_heat},
            {"prescribed_work", f.prescribed_work}, {"external_work", f.external_work}};
}

SolverStatistics statistics_of(const IntegratorStats& s, const std::string& backend) {
    (void)backend;
    return {{"steps", s.steps},
            {"failed_steps", s.failed_steps},
            {"error_test_failures", s.error_test_failures},
            {"convergence_failures", s.convergence_failures},
            {"refused_states", s.refused_states},
            {"trial_rebuilds", s.trial_rebuilds},
            {"rhs_evaluations", s.rhs_evaluations},
            {"jacobian_setups", s.jacobian_setups},
            {"preconditioner_setups", s.preconditioner_setups},
            {"preconditioner_rescales", s.preconditioner_rescales},
            {"preconditioner_solves", s.preconditioner_solves},
            {"newton_iterations", s.newton_iterations},
            {"linear_iterations", s.linear_iterations},
            {"jacobian_products", s.jacobian_products},
            {"neighbor_rebuilds", s.neighbor_rebuilds},
            {"model_evaluations", s.model_evaluations},
            {"klu_symbolic_analyses", s.klu_symbolic_analyses},
            {"rhs_seconds", s.rhs_seconds},
            {"jacobian_seconds", s.jacobian_seconds},
            {"linear_solve_seconds", s.linear_solve_seconds},
            {"jacobian_product_seconds", s.jacobian_product_seconds},
            {"preconditioner_solve_seconds", s.preconditioner_solve_seconds},
            {"total_seconds", s.total_seconds}};
}

/// Runs @p body on the process that writes files (the only one, or rank 0); in a distributed
/// run every process then fails with the root's error, if any, so that all end the same way.
void on_root(const Simulation& sim, const std::function<void()>& body) { sim.model().on_root(body); }

/// The checkpoint of state @p y (layout of sim.state()) at time @p time of @p sim's system:
/// the whole state on the root, empty elsewhere. Collective.
CheckpointData checkpoint_of(const Simulation& sim, double time, const double* y, const EnergyFlows& f,
                             const std::string& case_text, std::int64_t step) {
    CheckpointData data;
    const Vector whole = sim.gathered_state(y);
    const StateLayout layout{sim.system().dim(), sim.system().size()};
    data.time = time;
    data.step = step;
    data.box = sim.system().box();
    data.masses = sim.system().masses();
    if (!sim.is_root()) return data;
    data.x = layout.positions(whole.data());
    data.v = layout.velocities(whole.data());
    data.T = layout.temperatures(whole.data());
    data.case_text = case_text;
    data.extra = {{"dissipated", f.dissipated},          {"reservoir_heat", f.reservoir_heat},
                  {"prescribed_work", f.prescribed_work}, {"external_work", f.external_work},
                  {"closure_defect", f.closure_defect}};
    return data;
}

/// Identity of a file, to notice when the output is removed or replaced during a run.
struct FileIdentity {
    dev_t device = 0;
    ino_t inode = 0;
};

/// Installs the run's stop flag and blow-up check on the simulation, and removes them again.
/// A model whose processes cannot stop alone watches no flag inside a step; they agree on a
/// stop between advances (Simulation::set_stop_flag).
class IntegratorWatch {
public:
    IntegratorWatch(Simulation& sim, const std::atomic<bool>* stop, BlowUpDetector& detector,
                    RunObservables& measures)
        : sim_(sim) {
        sim_.set_stop_flag(stop);
        // The blow-up check first: it fails on every process alike before the sums evaluate a bad state.
        sim_.set_step_check([&detector, &measures, &sim](double t, const double* y) {
            detector.check(t, y);
            measures.step_accepted(sim.model(), t);
        });
    }
    ~IntegratorWatch() {
        sim_.set_stop_flag(nullptr);
        sim_.set_step_check({});
    }
    IntegratorWatch(const IntegratorWatch&) = delete;
    IntegratorWatch& operator=(const IntegratorWatch&) = delete;

private:
    Simulation& sim_;
};

/// Writes frames and checkpoints for one run.
class RunRecorder {
public:
    RunRecorder(Simulation& sim, const RunOptions& options, const std::string& case_text, std::int64_t first_step,
                const RunObservables& measures)
        : sim_(sim), options_(options), case_text_(case_text), measures_(measures), first_step_(first_step) {
        on_root(sim_, [&] {
            writer_.emplace(options.output, sim.system().box(), sim.system().masses(),
                            writer_options(case_text, options.author));
            output_identity_ = identity_of_output();
        });
    }

    std::int64_t step_number() const { return first_step_ + sim_.stats().steps; }

    EnergyParts write_frame() {
        const std::lock_guard<std::mutex> io(io_mutex_);
        // Collective: every process contributes its particles; the root writes.
        const Vector whole = sim_.gathered_state();
        Matrix forces;
        if (options_.write_forces) forces = sim_.gathered_forces();
        const std::vector<ParticleScalarField> fields = particle_scalars();
        const EnergyParts energy = sim_.energy();
        const EnergyFlows flows = sim_.flows();
        const std::map<std::string, double> values = all_observables(energy, flows);
        on_root(sim_, [&] {
            const StateLayout layout{sim_.system().dim(), sim_.system().size()};
            const Matrix x = layout.positions(whole.data()), v = layout.velocities(whole.data());
            const Vector T = layout.temperatures(whole.data());
            writer_->append_frame(step_number(), sim_.time(), x, v, T, options_.write_forces ? &forces : nullptr,
                                  &fields);
            writer_->append_observables(step_number(), sim_.time(), values);
            writer_->flush();
            require_output_in_place();
        });
        ++frames_;
        stats_at_last_frame_ = statistics_of(sim_.stats(), sim_.integrator().description());
        return energy;
    }

    /// The `[run] fields` of the current state, in the order given (every particle on the root). Collective.
    std::vector<ParticleScalarField> particle_scalars() {
        std::vector<ParticleScalarField> scalars;
        if (options_.fields.empty()) return scalars;
        const ParticleFields fields = sim_.gathered_fields();
        for (const std::string& name : options_.fields) {
            const ParticleFieldInfo& info = *find_particle_field(name);  // validated by RunOptions
            scalars.push_back({info.name, info.unit, fields.*info.member});
        }
        return scalars;
    }

    /// After a solver failure or a blow-up: checkpoints @p good, finishes the file and
    /// throws @p what with where the good state went.
    [[noreturn]] void abandon(const GoodState& good, const std::string& what) {
        std::string message = what;
        const std::string checkpoint = options_.checkpoint_path();
        try {
            const std::lock_guard<std::mutex> io(io_mutex_);
            checkpoint_good_state(good, true);
            message += fmt::format("; the last good state (t = {}, step {}) is checkpointed in {}", good.time, good.step,
                                   checkpoint);
        } catch (const Error& error) {
            message += fmt::format("; the checkpoint of the last good state (t = {}, step {}) failed too: {}", good.time,
                                   good.step, error.what());
        }
        try {
            finish();
        } catch (const Error& error) {
            message += std::string("; ") + error.what();
        }
        throw Error(message);
    }

    void write_checkpoint_now() {
        const std::lock_guard<std::mutex> io(io_mutex_);
        CheckpointData data = make_checkpoint(sim_, case_text_, step_number());
        data.author = options_.author;
        data.observables = all_observables(sim_.energy(), sim_.flows());
        keep_cumulative(data, measures_.cumulative(sim_.model(), sim_.state()));
        on_root(sim_, [&] {
            try {
                write_checkpoint(options_.checkpoint_path(), data);
            } catch (const Error&) {
                require_output_in_place();  // a removed directory is the cause to name, not its symptom
                throw;
            }
        });
    }

    void finish() {
        const std::lock_guard<std::mutex> io(io_mutex_);
        close_output(statistics_of(sim_.stats(), sim_.integrator().description()));
    }

    /// From the stop watchdog's thread, while the run's thread is inside a long call: the
    /// checkpoint of @p good and the finished file (statistics as of the last frame). Keeps the
    /// output to itself from then on: the run's thread blocks at its next write until the
    /// process ends. Returns an error message, empty on success.
    std::string take_over(const GoodState& good) {
        io_mutex_.lock();  // never unlocked: the process ends after this
        std::string error;
        try {
            checkpoint_good_state(good, false);  // no collective, no model call from this thread
        } catch (const Error& e) {
            error = std::string("the checkpoint of the last completed step failed: ") + e.what();
        }
        try {
            close_output(stats_at_last_frame_);
        } catch (const Error& e) {
            error += (error.empty() ? "" : "; ") + std::string(e.what());
        }
        return error;
    }

    /// Frames written (from the watchdog's thread too, once it has taken over); the same on every process.
    std::int64_t frames() const { return frames_; }

private:
    /// The energies and flows with the run's measures (groups, planes, regions) now. Collective.
    std::map<std::string, double> all_observables(const EnergyParts& energy, const EnergyFlows& flows) {
        std::map<std::string, double> values = observables(energy, flows);
        values.merge(measures_.values(sim_.model(), sim_.time(), sim_.state()));
        return values;
    }

    /// Checkpoints @p good (the caller holds io_mutex_), with the cumulative observables as of
    /// that step when @p with_observables (collective: the run's thread only).
    void checkpoint_good_state(const GoodState& good, bool with_observables) {
        CheckpointData data = checkpoint_of(sim_, good.time, good.y.data(), good.flows, case_text_, good.step);
        if (with_observables) keep_cumulative(data, measures_.cumulative(sim_.model(), good.y.data()));
        on_root(sim_, [&] { write_checkpoint(options_.checkpoint_path(), data); });
    }

    /// Stores @p totals in @p data's extra values for observables_from_checkpoint.
    static void keep_cumulative(CheckpointData& data, const std::map<std::string, double>& totals) {
        for (const auto& [name, value] : totals) data.extra[std::string(checkpoint_observable_prefix) + name] = value;
    }

    /// Writes the case and @p statistics under /parameters and closes the file (the caller holds io_mutex_).
    void close_output(const SolverStatistics& statistics) {
        on_root(sim_, [&] {
            writer_->write_parameters(case_text_, statistics);
            writer_->close();
        });
    }

    FileIdentity identity_of_output() const {
        struct stat status {};
        if (::stat(options_.output.c_str(), &status) != 0)
            throw Error(fmt::format("run.output '{}': cannot stat the file just created: {}", options_.output,
                                    std::strerror(errno)));
        return {status.st_dev, status.st_ino};
    }

    /// Frames written to a file that was unlinked (its directory removed) are lost: stop.
    void require_output_in_place() const {
        struct stat status {};
        if (::stat(options_.output.c_str(), &status) != 0)
            throw Error(fmt::format("run.output '{}' disappeared during the run ({}): was it or its directory "
                                    "removed?",
                                    options_.output, std::strerror(errno)));
        if (status.st_dev != output_identity_.device || status.st_ino != output_identity_.inode)
            throw Error(fmt::format("run.output '{}' was replaced by another file during the run", options_.output));
    }

    static H5mdWriterOptions writer_options(const std::string& case_text, const std::string& author) {
        H5mdWriterOptions o;
        o.case_text = case_text;
        o.author = author;
        return o;
    }

    Simulation& sim_;
    const RunOptions& options_;
    const std::string& case_text_;
    const RunObservables& measures_;
    std::mutex io_mutex_;  // the stop watchdog's thread may take the output over
    SolverStatistics stats_at_last_frame_;
    std::int64_t first_step_;
    std::optional<H5mdWriter> writer_;  // on the root only
    FileIdentity output_identity_;
    std::int64_t frames_ = 0;
};

}  // namespace

CheckpointData make_checkpoint(const Simulation& sim, const std::string& case_text, std::int64_t step) {
    return checkpoint_of(sim, sim.time(), sim.state(), sim.flows(), case_text, step);
}

std::map<std::string, double> observables_from_checkpoint(const CheckpointData& data) {
    std::map<std::string, double> totals;
    const std::string prefix = checkpoint_observable_prefix;
    for (const auto& [key, value] : data.extra)
        if (key.compare(0, prefix.size(), prefix) == 0) totals[key.substr(prefix.size())] = value;
    return totals;
}

EnergyFlows flows_from_checkpoint(const CheckpointData& data) {
    auto value = [&](const char* key) {
        const auto it = data.extra.find(key);
        return it == data.extra.end() ? 0.0 : it->second;
    };
    EnergyFlows f;
    f.dissipated = value("dissipated");
    f.reservoir_heat = value("reservoir_heat");
    f.prescribed_work = value("prescribed_work");
    f.external_work = value("external_work");
    f.closure_defect = value("closure_defect");
    return f;
}

RunResult run_simulation(Simulation& sim, const RunOptions& options, const std::string& case_text,
                         const RunHooks& hooks, const RunContinuation& continuation) {
    options.validate();
    const double start = sim.time();
    require(options.t_end > start, "run.t_end (" + std::to_string(options.t_end) +
                                       ") must lie after the start time " + std::to_string(start));
    const auto wall_start = std::chrono::steady_clock::now();
    std::optional<OutputLock> lock;
    on_root(sim, [&] { lock.emplace(options.output); });  // before the writer truncates anything
    RunObservables measures(sim.model(), options.observables);
    measures.start(sim.model(), sim.time(), sim.state());
    measures.continue_from(continuation.observables);
    RunRecorder recorder(sim, options, case_text, continuation.first_step, measures);
    BlowUpDetector detector(sim, recorder.step_number());
    const IntegratorWatch watch(sim, hooks.stop_requested, detector, measures);
    StopArbiter arbiter;
    // Declared after what it uses, so it stops before they go.
    std::unique_ptr<StopWatchdog> watchdog;
    // Only where one process can end the run alone: a collective cannot run from a second thread.
    if (hooks.stop_requested && hooks.on_unanswered_stop && sim.model().stops_within_steps()) {
        watchdog = std::make_unique<StopWatchdog>(*hooks.stop_requested, hooks.stop_grace_seconds, arbiter, [&] {
            const GoodState good = detector.last_good_copy();
            const std::string error = recorder.take_over(good);
            lock->release();
            RunResult ended;
            ended.interrupted = true;
            ended.time = good.time;
            ended.total_steps = good.step;
            ended.frames = recorder.frames();
            ended.flows = good.flows;
            ended.output = options.output;
            ended.checkpoint = options.checkpoint_path();
            hooks.on_unanswered_stop(ended, error);
            std::_Exit(EXIT_FAILURE);  // it had to end the process
        });
    }
    // The run's own thread ends the run only when the watchdog has not taken it over.
    auto own_the_ending = [&] {
        if (!arbiter.claim_for_run()) StopWatchdog::wait_for_process_end();
    };

    RunResult result;
    result.output = options.output;
    result.checkpoint = options.checkpoint_path();
    result.initial_energy = recorder.write_frame();

    RunProgress progress;
    progress.start_time = start;
    progress.t_end = options.t_end;
    auto report = [&](bool frame, const EnergyParts& energy) {
        if (!hooks.on_progress) return;
        progress.time = sim.time();
        progress.steps = sim.stats().steps;
        progress.frames = recorder.frames();
        progress.wall_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
        progress.frame_written = frame;
        progress.energy = energy;
        hooks.on_progress(progress);
    };
    report(true, result.initial_energy);

    const auto frame_count = static_cast<std::int64_t>(std::ceil((options.t_end - start) / options.output_interval - 1e-9));
    double next_checkpoint = options.checkpoint_interval > 0.0 ? start + options.checkpoint_interval : INFINITY;
    auto stop_requested = [&] {
        const bool here = hooks.stop_requested && hooks.stop_requested->load();
        return sim.model().any_process(here);  // a stop on any process stops all
    };

    for (std::int64_t k = 1; k <= frame_count && !result.interrupted; ++k) {
        const double frame_time = std::min(options.t_end, start + double(k) * options.output_interval);
        const double from = sim.time();
        for (int part = 1; part <= options.progress_reports_per_frame; ++part) {
            if (stop_requested()) {
                result.interrupted = true;
                break;
            }
            const double target = part == options.progress_reports_per_frame
                                      ? frame_time
                                      : from + (frame_time - from) * part / options.progress_reports_per_frame;
            try {
                sim.advance_to(target);
                detector.follow_migration(sim);
            } catch (const StopRequested&) {
                result.interrupted = true;  // sim stands at its last completed step
                break;
            } catch (const Error& error) {
                own_the_ending();
                recorder.abandon(detector.last_good(), error.what());
            }
            if (part < options.progress_reports_per_frame) report(false, {});
        }
        if (result.interrupted) break;
        const EnergyParts energy = recorder.write_frame();
        if (sim.time() >= next_checkpoint) {
            recorder.write_checkpoint_now();
            while (next_checkpoint <= sim.time()) next_checkpoint += options.checkpoint_interval;
        }
        report(true, energy);
    }

    own_the_ending();
    recorder.write_checkpoint_now();
    recorder.finish();
    result.time = sim.time();
    result.frames = recorder.frames();
    result.total_steps = recorder.step_number();
    result.stats = sim.stats();
    result.final_energy = sim.energy();
    result.flows = sim.flows();
    return result;
}

}  // namespace mesotherm
