// `mesotherm restart CHECKPOINT.h5`: rebuilds the run from the case text stored in the
// checkpoint, puts the checkpoint's state and energy accounting back, and continues.
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "command.hpp"
#include "parallel_session.hpp"
#include "mesotherm/io/checkpoint.hpp"
#include "mesotherm/run.hpp"

namespace mesotherm::cli {
namespace {

namespace fs = std::filesystem;

struct RestartOptions {
    std::string checkpoint_path;
    double t_end = NAN;  ///< NaN: the case's run.t_end
    std::string output;
    bool quiet = false;
};

// "results/slab.checkpoint.h5" -> "results/slab-restart.h5".
std::string default_output(const std::string& original_output) {
    const fs::path path(original_output);
    return (path.parent_path() / (path.stem().string() + "-restart.h5")).string();
}

// The state vector y = [x, v, T] of a checkpoint.
Vector state_of(const CheckpointData& data, const StateLayout& layout) {
    Vector y(layout.size());
    layout.positions(y.data()) = data.x;
    layout.velocities(y.data()) = data.v;
    layout.temperatures(y.data()) = data.T;
    return y;
}

int restart_run(const RestartOptions& options) {
    CheckpointData data;
    try {
        data = read_checkpoint(options.checkpoint_path);
    } catch (const Error& error) {
        throw InputError(error.what());
    }
    const std::string name = options.checkpoint_path + " (case)";
    const Case original = parse_case_input(data.case_text, name, {});
    const std::string output = options.output.empty() ? default_output(original.run.output) : options.output;
    std::vector<std::string> overrides = {"run.output=" + toml_string(output),
                                          "run.checkpoint=" + toml_string(fs::path(output).replace_extension().string() +
                                                                          ".checkpoint.h5")};
    if (!std::isnan(options.t_end)) overrides.push_back(fmt::format("run.t_end={:.17g}", options.t_end));
    const Case run_case = parse_case_input(data.case_text, name, overrides);
    if (!(run_case.run.t_end > data.time))
        throw InputError(fmt::format("{}: the checkpoint is at t = {}, which is not before run.t_end = {} "
                                     "(give a later --t-end)",
                                     options.checkpoint_path, data.time, run_case.run.t_end));

    std::unique_ptr<Simulation> simulation;
    try {
        // Groups, masses and the box come from the case's initial state, as in the original run.
        System system = build_system(run_case);
        if (data.x.cols() != system.size() || data.x.rows() != system.dim())
            throw Error(fmt::format("the checkpoint holds {} particles in {}D but its case builds {} in {}D",
                                    data.x.cols(), data.x.rows(), system.size(), system.dim()));
        const Communicator* world = parallel_session().world();
        if (world == nullptr) {
            simulation = std::make_unique<Simulation>(system, run_case.model, run_case.integrator);
            const Vector y = state_of(data, simulation->layout());
            simulation->restart(data.time, y.data(), flows_from_checkpoint(data));
        } else {
            // Distributed: the domains are cut at the checkpoint's positions (any process count).
            system.positions() = data.x;
            system.velocities() = data.v;
            system.temperatures() = data.T;
            simulation = std::make_unique<Simulation>(system, run_case.model, run_case.integrator, data.time, world);
            const Vector y = Eigen::Map<const Vector>(simulation->state(), simulation->layout().size());
            simulation->restart(data.time, y.data(), flows_from_checkpoint(data));
        }
    } catch (const Error& error) {
        throw InputError(options.checkpoint_path + ": " + error.what());
    }
    return execute_run(*simulation, run_case, data.step, options.quiet, true, observables_from_checkpoint(data));
}

}  // namespace

Command add_restart_command(CLI::App& program) {
    auto options = std::make_shared<RestartOptions>();
    CLI::App* restart = program.add_subcommand(
        "restart", "Continue a run from its checkpoint (the case is the one stored in the checkpoint)");
    restart->add_option("checkpoint", options->checkpoint_path, "checkpoint file written by mesotherm run")
        ->required();
    restart->add_option("--t-end", options->t_end, "final time (default: the case's run.t_end)");
    restart->add_option("--output,-o", options->output,
                        "H5MD output file (default: <original output stem>-restart.h5)");
    restart->add_flag("--quiet,-q", options->quiet, "no progress display");
    return Command{restart, [options] { return restart_run(*options); }};
}

}  // namespace mesotherm::cli
