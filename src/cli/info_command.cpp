// `mesotherm info FILE.h5`: what an H5MD output (or checkpoint) holds: frames, times,
// particles, box, the case text it was run with and the solver statistics.
#include <iostream>
#include <memory>
#include <string>
#include <variant>

#include <fmt/format.h>

#include "command.hpp"
#include "mesotherm/io/checkpoint.hpp"
#include "mesotherm/io/h5md_reader.hpp"

namespace mesotherm::cli {
namespace {

struct InfoOptions {
    std::string path;
    bool no_case = false;
};

std::string describe_box(const Box& box) {
    std::string text;
    const char* axes = "xyz";
    for (int axis = 0; axis < box.dim; ++axis)
        text += fmt::format("  {}: [{:.10g}, {:.10g}] {}\n", axes[axis], box.lo[axis], box.hi[axis],
                            to_string(box.boundary[axis]));
    return text;
}

// Why a file has no solver statistics: a checkpoint keeps its counters and accumulated
// flows under /checkpoint instead; a trajectory gets them when its run ends.
std::string no_statistics_text(const std::string& path) {
    CheckpointData checkpoint;
    try {
        checkpoint = read_checkpoint(path);
    } catch (const Error&) {
        return "solver statistics: none yet (written when the run ends: it is still running, or it was killed)\n";
    }
    std::string text = fmt::format("checkpoint    t = {:.10g}, step {}: continue with `mesotherm restart {}`\n",
                                   checkpoint.time, checkpoint.step, path);
    for (const auto& [name, value] : checkpoint.counters) text += fmt::format("  {:<24}{:>18}\n", name, value);
    for (const auto& [name, value] : checkpoint.extra) text += fmt::format("  {:<24}{:>18.10g}\n", name, value);
    return text;
}

int show_info(const InfoOptions& options) {
    std::unique_ptr<H5mdReader> reader;
    try {
        reader = std::make_unique<H5mdReader>(options.path);
    } catch (const Error& error) {
        throw InputError(error.what());
    }
    const std::int64_t frames = reader->frame_count();
    std::string text = fmt::format("mesotherm info: {}\n", options.path);
    text += fmt::format("frames        {}\n", frames);
    if (frames > 0) {
        const auto times = reader->times();
        const auto steps = reader->steps();
        text += fmt::format("times         {:.10g} .. {:.10g}\n", times.front(), times.back());
        text += fmt::format("steps         {} .. {}\n", steps.front(), steps.back());
    }
    text += fmt::format("particles     {}\n", reader->particle_count());
    text += fmt::format("dimension     {}\n", reader->dimension());
    text += fmt::format("forces        {}\n", reader->has_forces() ? "stored" : "not stored");
    text += "box\n" + describe_box(reader->box());
    const auto names = reader->observable_names();
    if (!names.empty()) {
        text += "observables (last value)\n";
        for (const std::string& name : names) {
            const H5mdObservable series = reader->observable(name);
            if (series.values.empty()) continue;
            text += fmt::format("  {:<24}{:>18.10g}\n", name, series.values.back());
        }
    }
    const SolverStatistics stats = reader->solver_statistics();
    if (stats.empty()) text += no_statistics_text(options.path);
    else text += "solver statistics\n";
    for (const auto& [name, value] : stats) {
        if (std::holds_alternative<std::int64_t>(value))
            text += fmt::format("  {:<24}{:>18}\n", name, std::get<std::int64_t>(value));
        else
            text += fmt::format("  {:<24}{:>18.6g}\n", name, std::get<double>(value));
    }
    if (!options.no_case) {
        const std::string case_text = reader->case_text();
        text += case_text.empty() ? "case: none stored\n" : "case\n" + case_text;
        if (!case_text.empty() && case_text.back() != '\n') text += '\n';
    }
    std::cout << text;
    return exit_success;
}

}  // namespace

Command add_info_command(CLI::App& program) {
    auto options = std::make_shared<InfoOptions>();
    CLI::App* info = program.add_subcommand("info", "What an H5MD output or checkpoint holds");
    info->add_option("file", options->path, "H5MD file written by mesotherm")->required();
    info->add_flag("--no-case", options->no_case, "leave out the case text");
    return Command{info, [options] { return show_info(*options); }};
}

}  // namespace mesotherm::cli
