// `mesotherm check CASE.toml`: the model's analytic Jacobian against central finite
// differences at the case's initial state (optionally perturbed), block by block.
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "command.hpp"
#include "mesotherm/jacobian_check.hpp"
#include "mesotherm/model.hpp"

namespace mesotherm::cli {
namespace {

/// Largest relative error a correct Jacobian shows against central differences.
constexpr double tolerance = 1e-5;

struct CheckOptions {
    std::string case_path;
    double perturb = 0.0;
    unsigned seed = 1;
    bool json = false;
    std::vector<std::string> overrides;
};

// Moves every position by a uniform random amount in [-S, S] * spacing per axis, so the check
// also sees a disordered configuration (the perfect crystal hides many terms by symmetry).
void perturb_positions(Vector& y, const StateLayout& layout, double amount, unsigned seed) {
    std::mt19937 generator(seed);
    std::uniform_real_distribution<double> uniform(-amount, amount);
    auto x = layout.positions(y.data());
    for (int i = 0; i < layout.particles; ++i)
        for (int a = 0; a < layout.dim; ++a) x(a, i) += uniform(generator);
}

// One line per [[body]]: its particles and the sites the clearance rule dropped.
std::string body_lines(const Case& c, const std::vector<BodyPlacement>& placements) {
    std::string text;
    for (std::size_t k = 0; k < placements.size(); ++k)
        text += fmt::format("  body '{}': {} particles ({} of its {} sites dropped: closer than clearance {:g} to one "
                            "placed before)\n",
                            c.bodies[k].body.name, placements[k].members.size(), placements[k].dropped,
                            placements[k].sites, c.bodies[k].body.clearance);
    return text;
}

int run_check(const CheckOptions& options) {
    if (!std::isfinite(options.perturb) || options.perturb < 0.0 || options.perturb > 0.2)
        throw InputError(fmt::format("--perturb: must be in [0, 0.2] (times the spacing), got {}", options.perturb));
    const Case checked = load_case_input(options.case_path, options.overrides);
    std::unique_ptr<Model> model;
    std::vector<BodyPlacement> placements;
    try {
        model = std::make_unique<Model>(build_system(checked, &placements), checked.model);
    } catch (const Error& error) {
        throw InputError(checked.name + ": " + error.what());
    }
    Vector y = model->initial_state();
    const bool lattice_block = checked.system.initial_state.empty() && !checked.system.box_given;
    const double spacing = lattice_block ? checked.system.lattice.spacing : checked.potential.r0;
    if (options.perturb > 0.0) perturb_positions(y, model->layout(), options.perturb * spacing, options.seed);
    model->prepare_state(y.data());  // the perturbed state may lie beyond the neighbour skin

    std::vector<RhsPart> parts = {RhsPart::Full};
    if (checked.integrator.method == Method::ArkodeImex) {
        parts.push_back(RhsPart::Explicit);
        parts.push_back(RhsPart::Implicit);
    }
    // Block errors keyed "x_v" for the full part, "explicit.x_v" for the others.
    std::map<std::string, double> blocks;
    double max_error = 0.0;
    std::string worst;
    for (RhsPart part : parts) {
        JacobianCheckOptions check;
        check.part = part;
        const JacobianCheckResult result = check_jacobian(*model, 0.0, y.data(), check);
        const std::string prefix = part == RhsPart::Full ? "" : to_string(part) + ".";
        for (const auto& [block, error] : result.block_error) blocks[prefix + block] = error;
        if (result.max_error > max_error || worst.empty()) {
            max_error = result.max_error;
            worst = prefix + result.worst_block;
        }
    }

    if (options.json) {
        std::string text = "{\"blocks\": {";
        bool first = true;
        for (const auto& [block, error] : blocks) {
            text += fmt::format("{}\"{}\": {}", first ? "" : ", ", block, std::isfinite(error) ? fmt::format("{}", error) : "null");
            first = false;
        }
        text += fmt::format("}}, \"max\": {}}}\n", std::isfinite(max_error) ? fmt::format("{}", max_error) : "null");
        std::cout << text;
    } else {
        std::string text = fmt::format("mesotherm check: {} ({} particles, perturbation {} x spacing)\n",
                                       checked.name, model->layout().particles, options.perturb);
        text += body_lines(checked, placements);
        text += fmt::format("  {:<20}{:>14}\n", "block", "rel. error");
        for (const auto& [block, error] : blocks) text += fmt::format("  {:<20}{:>14.3e}\n", block, error);
        text += fmt::format("  largest: {:.3e} in {} ({} the tolerance {:.0e})\n", max_error, worst,
                            max_error <= tolerance ? "within" : "ABOVE", tolerance);
        std::cout << text;
    }
    return std::isfinite(max_error) && max_error <= tolerance ? exit_success : exit_failure;
}

}  // namespace

Command add_check_command(CLI::App& program) {
    auto options = std::make_shared<CheckOptions>();
    CLI::App* check = program.add_subcommand(
        "check", "Compare the model's analytic Jacobian with finite differences at the case's initial state");
    add_case_arguments(check, options->case_path, options->overrides);
    check->add_option("--perturb", options->perturb,
                      "displace positions at random by up to this times the spacing (default 0)");
    check->add_option("--seed", options->seed, "seed of the random displacement (default 1)");
    check->add_flag("--json", options->json, "print {\"blocks\": {...}, \"max\": e}");
    return Command{check, [options] { return run_check(*options); }};
}

}  // namespace mesotherm::cli
