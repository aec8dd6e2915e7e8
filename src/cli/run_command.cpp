// `mesotherm run CASE.toml`: integrates a case to run.t_end, writing H5MD frames, observables
// and checkpoints, with a progress display, a clean stop on Ctrl-C and an energy summary.
// execute_run is shared with `mesotherm restart`.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "command.hpp"
#include "mesotherm/run.hpp"
#include "mesotherm/parallel/communicator.hpp"
#include "parallel_session.hpp"

namespace mesotherm::cli {
namespace {

namespace fs = std::filesystem;

/// What the running command's signal handler sets: the run's stop flag and the signal.
struct StopRequest {
    std::atomic<bool> requested{false};
    std::atomic<int> signal{0};
};

// A signal handler can only reach the run's stop request through a variable of static
// storage; it holds a pointer to the request the running command owns, cleared on return.
std::atomic<StopRequest*> stop_request_of_running_command{nullptr};

extern "C" void request_stop(int signal) {
    StopRequest* request = stop_request_of_running_command.load();
    if (request == nullptr) return;
    request->signal.store(signal);
    request->requested.store(true);
}

/// Installs SIGINT/SIGTERM handlers that fill @p request, and restores the old ones on exit.
/// The handlers reset themselves: a second signal ends the process at once.
class StopOnSignal {
public:
    explicit StopOnSignal(StopRequest& request) {
        stop_request_of_running_command.store(&request);
        struct sigaction action {};
        action.sa_handler = request_stop;
        action.sa_flags = SA_RESETHAND;
        sigemptyset(&action.sa_mask);
        sigaction(SIGINT, &action, &old_int_);
        sigaction(SIGTERM, &action, &old_term_);
    }
    ~StopOnSignal() {
        sigaction(SIGINT, &old_int_, nullptr);
        sigaction(SIGTERM, &old_term_, nullptr);
        stop_request_of_running_command.store(nullptr);
    }
    StopOnSignal(const StopOnSignal&) = delete;
    StopOnSignal& operator=(const StopOnSignal&) = delete;

private:
    struct sigaction old_int_ {};
    struct sigaction old_term_ {};
};

std::string clock_text(double seconds) {
    if (!std::isfinite(seconds) || seconds < 0) return "--:--";
    const auto total = static_cast<long long>(seconds + 0.5);
    if (total >= 3600) return fmt::format("{}:{:02}:{:02}", total / 3600, total / 60 % 60, total % 60);
    return fmt::format("{}:{:02}", total / 60, total % 60);
}

// On a terminal: one line redrawn with \r; otherwise (a log file): one line per frame.
void show_progress(const RunProgress& p, std::int64_t first_step, bool terminal) {
    const std::int64_t step = first_step + p.steps;  // a restart continues the file's numbering
    const double span = p.t_end - p.start_time;
    const double done = span > 0 ? std::clamp((p.time - p.start_time) / span, 0.0, 1.0) : 1.0;
    const double eta = done > 0 ? p.wall_seconds * (1.0 - done) / done : -1.0;
    if (terminal) {
        constexpr int width = 30;
        const int filled = static_cast<int>(done * width);
        std::cerr << fmt::format("\r[{}{}] {:3.0f}%  t = {:.4g} / {:.4g}  steps {}  frames {}  ETA {}   ",
                                 std::string(filled, '#'), std::string(width - filled, '.'), 100 * done, p.time,
                                 p.t_end, step, p.frames, clock_text(eta))
                  << std::flush;
    } else if (p.frame_written) {
        std::cerr << fmt::format("t = {:.6g} / {:.6g}  steps {}  frames {}  H = {:.10g}  wall {:.1f} s  ETA {}\n",
                                 p.time, p.t_end, step, p.frames, p.energy.total(), p.wall_seconds,
                                 clock_text(eta));
    }
}

/// Where the run started, for the summary: a fresh start or a restart from a checkpoint.
struct RunStart {
    bool restarted = false;
    double time = 0.0;
    std::int64_t step = 0;
    EnergyFlows flows;  ///< accumulated flows at the start (a checkpoint's totals when restarted)
};

std::string summary(const RunResult& r, const RunStart& start, const std::string& backend) {
    const EnergyParts& e = r.final_energy;
    const EnergyFlows& f = r.flows;
    const double supplied = f.supplied() - start.flows.supplied();
    const double change = e.total() - r.initial_energy.total();
    const char* state = r.interrupted ? "stopped" : "finished";
    std::string text =
        start.restarted
            ? fmt::format("mesotherm restart: {} at t = {} (continued from t = {}, step {}): {} frames in {}\n", state,
                          r.time, start.time, start.step, r.frames, r.output)
            : fmt::format("mesotherm run: {} at t = {}: {} frames in {}\n", state, r.time, r.frames, r.output);
    text += fmt::format("  checkpoint {}\n", r.checkpoint);
    text += fmt::format("\nsolver ({}){}\n", backend, start.restarted ? ", counts since the restart" : "");
    std::string stats = to_string(r.stats);
    std::size_t at = 0;
    while (at < stats.size()) {
        const std::size_t end = stats.find('\n', at);
        text += "  " + stats.substr(at, end - at) + "\n";
        if (end == std::string::npos) break;
        at = end + 1;
    }
    text += "\nenergy budget\n";
    const auto row = [&](const char* name, double value) { text += fmt::format("  {:<34}{:>18.10g}\n", name, value); };
    row("kinetic", e.kinetic);
    row("potential", e.potential);
    row("thermal", e.thermal);
    row("total H(t)", e.total());
    if (start.restarted) text += " totals since the first start (continued from the checkpoint)\n";
    row("dissipated (into heat)", f.dissipated);
    row("reservoir heat", f.reservoir_heat);
    row("prescribed work", f.prescribed_work);
    row("external work", f.external_work);
    if (start.restarted) text += fmt::format(" changes since the restart at t = {}\n", start.time);
    const double defect = f.closure_defect - start.flows.closure_defect;
    row("closure defect (paper closure)", defect);
    row(start.restarted ? "H(t) - H(restart)" : "H(t) - H(start)", change);
    row(start.restarted ? "supplied since restart" : "supplied since start", supplied);
    row("H change - supplied - defect", change - supplied - defect);
    return text;
}

void create_parent_directory(const std::string& path) {
    const fs::path parent = fs::path(path).parent_path();
    if (parent.empty()) return;
    std::error_code error;
    fs::create_directories(parent, error);
    if (error) throw InputError(path + ": cannot create directory " + parent.string() + ": " + error.message());
}

struct RunCommandOptions {
    std::string case_path;
    std::string output;
    std::vector<std::string> overrides;
    bool quiet = false;
};

int run_case(const RunCommandOptions& options) {
    std::vector<std::string> overrides = options.overrides;
    if (!options.output.empty()) overrides.push_back("run.output=" + toml_string(options.output));
    const Case run_case = load_case_input(options.case_path, overrides);
    std::unique_ptr<Simulation> simulation;
    try {
        simulation = std::make_unique<Simulation>(build_system(run_case), run_case.model, run_case.integrator, 0.0,
                                                  parallel_session().world());
    } catch (const Error& error) {
        throw InputError(run_case.name + ": " + error.what());
    }
    return execute_run(*simulation, run_case, 0, options.quiet);
}

}  // namespace

namespace {

/// A stop the run's thread could not answer within the grace period (it is inside one long
/// factorisation): the watchdog has written the checkpoint and finished the file; exit now.
[[noreturn]] void end_after_unanswered_stop(int signal, const RunResult& ended, const std::string& error,
                                             bool progress_line_open) {
    std::cout.flush();
    if (progress_line_open) std::cerr << '\n';
    const char* name = signal == SIGTERM ? "SIGTERM" : "SIGINT";
    if (!error.empty()) {
        std::cerr << "mesotherm: error: stopped by " << name << " during a long solver call: " << error
                  << " (frames written so far are kept in " << ended.output << ")" << std::endl;
        std::_Exit(exit_failure);
    }
    std::cerr << "mesotherm: stopped by " << name << " at t = " << ended.time
              << " (the last completed step; the solver was inside one long call); continue with: mesotherm restart "
              << ended.checkpoint << std::endl;
    std::_Exit(exit_status_after_signal(signal));
}

}  // namespace

std::string description_of(Simulation& simulation) {
    std::string text = simulation.integrator().description();
    if (simulation.processes() > 1)
        text += fmt::format(", {} MPI processes, {} re-cuts (particle migrations)", simulation.processes(),
                            simulation.rebalances());
    return text;
}

std::string toml_string(const std::string& value) {
    std::string text = "\"";
    for (char c : value) {
        if (c == '"' || c == '\\') text += '\\';
        text += c;
    }
    return text + "\"";
}

int execute_run(Simulation& simulation, const Case& run_case, std::int64_t first_step, bool quiet, bool restarted,
                const std::map<std::string, double>& observables_at_start) {
    const RunOptions& options = run_case.run;
    if (!(options.t_end > simulation.time()))
        throw InputError(fmt::format("{}: run.t_end = {} must lie after the start time {}", run_case.name,
                                     options.t_end, simulation.time()));
    create_parent_directory(options.output);
    create_parent_directory(options.checkpoint_path());

    StopRequest stop;
    StopOnSignal stop_on_signal(stop);
    const bool prints = simulation.is_root();  // one report for all processes of a distributed run
    quiet = quiet || !prints;
    const bool terminal = ::isatty(2) == 1;
    RunHooks hooks;
    hooks.stop_requested = &stop.requested;
    if (!quiet)
        hooks.on_progress = [terminal, first_step](const RunProgress& p) { show_progress(p, first_step, terminal); };
    hooks.on_unanswered_stop = [&stop, quiet, terminal](const RunResult& ended, const std::string& error) {
        end_after_unanswered_stop(stop.signal.load(), ended, error, !quiet && terminal);
    };

    const RunStart start{restarted, simulation.time(), first_step, simulation.flows()};
    RunContinuation continuation;
    continuation.first_step = first_step;
    continuation.observables = observables_at_start;
    RunResult result;
    try {
        result = run_simulation(simulation, options, run_case.run_text, hooks, continuation);
    } catch (const Error& error) {
        if (!prints) return exit_failure;
        if (!quiet && terminal) std::cerr << '\n';
        std::string line = error.what();
        for (char& c : line)
            if (c == '\n') c = ' ';
        std::cerr << "mesotherm: error: " << (restarted ? "restart" : "run") << " failed: " << line
                  << " (frames written so far are kept in "
                  << options.output << ")\n";
        return exit_failure;
    }
    if (!quiet && terminal) std::cerr << '\n';
    if (prints) std::cout << summary(result, start, description_of(simulation));
    if (result.interrupted) {
        // The signal any process received (mpirun passes it to some processes before others).
        const int signal = simulation.model().largest_on_any_process(stop.signal.load());
        if (!prints) return exit_status_after_signal(signal);
        std::cerr << "mesotherm: stopped by " << (signal == SIGTERM ? "SIGTERM" : "SIGINT") << " at t = " << result.time
                  << "; continue with: mesotherm restart " << result.checkpoint << "\n";
        return exit_status_after_signal(signal);
    }
    return exit_success;
}

Command add_run_command(CLI::App& program) {
    auto options = std::make_shared<RunCommandOptions>();
    CLI::App* run = program.add_subcommand(
        "run", "Integrate a case to run.t_end, writing H5MD frames, observables and checkpoints");
    add_case_arguments(run, options->case_path, options->overrides);
    run->add_option("--output,-o", options->output, "H5MD output file (default: the case's run.output)");
    run->add_flag("--quiet,-q", options->quiet, "no progress display");
    return Command{run, [options] { return run_case(*options); }};
}

}  // namespace mesotherm::cli
