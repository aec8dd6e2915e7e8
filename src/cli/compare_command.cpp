// `mesotherm compare`: runs a case with several integrators and tolerances against one cached
// tight-tolerance reference, prints a table, writes the CSV and (optionally) the
// work-precision diagram (docs/comparing.md).
#include "compare_command.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mesotherm/compare.hpp"

namespace mesotherm::cli {
namespace {

struct CompareArguments {
    std::string case_path;
    std::vector<std::string> methods;
    std::vector<double> rtols;
    double reference_rtol = 1e-10;
    std::string csv;
    std::string plot;
    std::string reference_cache;
    int repeats = 1;
    std::vector<std::string> overrides;
};

std::string stem_of(const std::string& path) { return std::filesystem::path(path).stem().string(); }

/// Where the plotting script lives: $MESOTHERM_SCRIPTS, else the source tree this was built from.
std::string plot_script() {
    if (const char* dir = std::getenv("MESOTHERM_SCRIPTS")) return std::string(dir) + "/plot-work-precision";
    return std::string(MESOTHERM_SCRIPTS_DIR) + "/plot-work-precision";
}

std::string shell_quoted(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

void print_run(const RunRecord& r) {
    if (!r.ok) {
        std::cout << fmt::format("{:<22} {:>9} failed: {}\n", r.method,
                                 std::isnan(r.rtol) ? std::string("-") : fmt::format("{:.1e}", r.rtol), r.message);
        return;
    }
    std::cout << fmt::format("{:<22} {:>9} {:>9.3f} {:>8} {:>6} {:>9} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e}\n", r.method,
                             std::isnan(r.rtol) ? std::string("-") : fmt::format("{:.1e}", r.rtol), r.wall_seconds,
                             r.steps, r.failed_steps, r.rhs_evaluations, r.position_error, r.velocity_error,
                             r.temperature_error, r.energy_error);
}

int run_compare(CompareArguments args) {
    const Case c = load_case_input(args.case_path, args.overrides);
    for (const std::string& m : args.methods) {
        try {
            (void)parse_method_spec(m);
        } catch (const Error& e) {
            throw InputError(std::string("--methods: ") + e.what());
        }
    }
    for (double r : args.rtols) {
        if (!(r > 0.0) || !std::isfinite(r)) throw InputError(fmt::format("--rtol: {} is not a positive tolerance", r));
    }
    if (!(args.reference_rtol > 0.0)) throw InputError("--reference-rtol must be positive");
    if (args.repeats < 1) throw InputError("--repeats must be at least 1");
    const System system = build_system_input(c);
    if (args.csv.empty()) args.csv = "results/" + stem_of(c.name) + "-compare.csv";
    if (args.reference_cache.empty()) args.reference_cache = "results/" + stem_of(c.name) + "-reference.h5";
    for (const std::string& path : {args.csv, args.reference_cache, args.plot}) {
        const auto parent = std::filesystem::path(path).parent_path();
        if (!path.empty() && !parent.empty()) std::filesystem::create_directories(parent);
    }

    CompareOptions options;
    options.reference_rtol = args.reference_rtol;
    options.reference_cache = args.reference_cache;
    options.repeats = args.repeats;
    options.on_run = print_run;
    std::cout << fmt::format("{}: t_end = {}, reference cvode-bdf at rtol {:.1e} (cache {})\n", c.name, c.run.t_end,
                             args.reference_rtol, args.reference_cache);
    std::cout << fmt::format("{:<22} {:>9} {:>9} {:>8} {:>6} {:>9} {:>10} {:>10} {:>10} {:>10}\n", "method", "rtol",
                             "wall [s]", "steps", "fails", "rhs", "err x", "err v", "err T", "err H");
    const ComparisonResult result =
        compare_integrators(system, c.model, c.integrator, c.run.t_end, args.methods, args.rtols, options);
    write_comparison_csv(result, args.csv);
    std::cout << fmt::format("reference: {} ({} steps){}\nwrote {}\n", result.reference_key, result.reference.steps,
                             result.reference_from_cache ? ", read from cache" : "", args.csv);
    if (!args.plot.empty()) {
        const std::string command = "/usr/bin/python3 " + shell_quoted(plot_script()) + " " + shell_quoted(args.csv) + " " +
                                    shell_quoted(args.plot);
        if (std::system(command.c_str()) != 0) {
            std::cerr << "mesotherm: error: the work-precision plot failed (" << command << ")\n";
            return exit_failure;
        }
        std::cout << "wrote " << args.plot << "\n";
    }
    for (const RunRecord& r : result.runs) {
        if (!r.ok) return exit_failure;
    }
    return exit_success;
}

}  // namespace

Command add_compare_command(CLI::App& program) {
    auto args = std::make_shared<CompareArguments>();
    CLI::App* cmd = program.add_subcommand(
        "compare", "Run a case with several methods and tolerances against a tight reference (work-precision)");
    add_case_arguments(cmd, args->case_path, args->overrides);
    cmd->add_option("--methods", args->methods, "method specs, e.g. cvode-bdf:klu,arkode-imex:gmres,verlet:dt=1e-3")
        ->required()
        ->delimiter(',');
    cmd->add_option("--rtol", args->rtols, "relative tolerances, e.g. 1e-4,1e-6,1e-8")->required()->delimiter(',');
    cmd->add_option("--reference-rtol", args->reference_rtol, "tolerance of the cvode-bdf reference (default 1e-10)");
    cmd->add_option("--csv", args->csv, "CSV output (default results/<case>-compare.csv)");
    cmd->add_option("--plot", args->plot, "work-precision diagram (PNG) drawn with matplotlib");
    cmd->add_option("--reference-cache", args->reference_cache,
                    "file caching the reference solution (default results/<case>-reference.h5)");
    cmd->add_option("--repeats", args->repeats, "time each run this many times, keep the fastest (default 1)");
    return Command{cmd, [args] { return run_compare(*args); }};
}

}  // namespace mesotherm::cli
