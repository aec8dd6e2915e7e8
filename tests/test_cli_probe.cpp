// The `mesotherm` program end to end: exit codes, one-line errors for every bad case in
// tests/data/cases, and `probe --json` output that parses and carries the case's physics.
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_files.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path source_dir = MESOTHERM_SOURCE_DIR;
const fs::path bad_cases_dir = source_dir / "tests" / "data" / "cases";
const std::string example = (source_dir / "examples" / "melting-slab.toml").string();

struct Outcome {
    int status = -1;
    std::string out;
    std::string err;
};

using mesotherm::testing::slurp;

std::string quoted(const std::string& word) { return mesotherm::testing::shell_quoted(word); }

// Runs the built CLI with @p args, capturing stdout and stderr separately.
Outcome run_cli(const std::vector<std::string>& args) {
    const fs::path dir = mesotherm::testing::process_scratch("mesotherm_cli_");
    const fs::path out = dir / "stdout", err = dir / "stderr";
    std::string command = quoted(MESOTHERM_CLI_PATH);
    for (const std::string& arg : args) command += " " + quoted(arg);
    command += " >" + quoted(out.string()) + " 2>" + quoted(err.string());
    const int raw = std::system(command.c_str());
    Outcome outcome;
    outcome.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    outcome.out = slurp(out);
    outcome.err = slurp(err);
    return outcome;
}

// Parses a flat JSON object {"key": number, ...}; null reads as NaN, a string value goes to
// @p strings (when given); fails the test on anything else.
std::map<std::string, double> parse_flat_json(const std::string& text,
                                              std::map<std::string, std::string>* strings = nullptr) {
    std::map<std::string, double> values;
    const std::regex object(R"(^\s*\{(.*)\}\s*$)");
    std::smatch match;
    EXPECT_TRUE(std::regex_match(text, match, object)) << "not one JSON object: " << text;
    if (match.empty()) return values;
    const std::string body = match[1];
    const std::regex member(
        R"re(\s*"([a-z_]+)"\s*:\s*(-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][-+]?[0-9]+)?|null|"[^"\\]*")\s*(,|$))re");
    auto position = body.cbegin();
    while (position != body.cend()) {
        std::smatch item;
        const bool ok = std::regex_search(position, body.cend(), item, member,
                                          std::regex_constants::match_continuous);
        EXPECT_TRUE(ok) << "bad JSON member at: " << std::string(position, body.cend());
        if (!ok) break;
        EXPECT_EQ(values.count(item[1]), 0u) << "duplicate key " << item[1];
        const std::string value = item[2];
        if (value.front() == '"') {
            EXPECT_NE(strings, nullptr) << "unexpected string member " << item[1];
            if (strings != nullptr) (*strings)[item[1]] = value.substr(1, value.size() - 2);
        } else {
            values[item[1]] = value == "null" ? std::nan("") : std::stod(value);
        }
        position = item[0].second;
    }
    return values;
}

std::map<std::string, double> probe_json(const std::vector<std::string>& extra,
                                         std::map<std::string, std::string>* strings = nullptr) {
    std::vector<std::string> args = {"probe", example, "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Outcome outcome = run_cli(args);
    EXPECT_EQ(outcome.status, 0) << outcome.err;
    EXPECT_EQ(outcome.err, "");
    std::map<std::string, std::string> ignored;
    return parse_flat_json(outcome.out, strings != nullptr ? strings : &ignored);
}

std::vector<std::string> bad_case_names() { return mesotherm::testing::toml_stems(bad_cases_dir); }

void expect_bad_input(const Outcome& outcome, const std::string& fragment) {
    EXPECT_EQ(outcome.status, 2);
    EXPECT_EQ(outcome.out, "") << "nothing may reach stdout on bad input";
    EXPECT_EQ(outcome.err.rfind("mesotherm: error: ", 0), 0u) << outcome.err;
    EXPECT_EQ(std::count(outcome.err.begin(), outcome.err.end(), '\n'), 1) << "one line: " << outcome.err;
    EXPECT_NE(outcome.err.find(fragment), std::string::npos) << "expected '" << fragment << "' in " << outcome.err;
}

class CliBadCase : public ::testing::TestWithParam<std::string> {};

TEST_P(CliBadCase, ExitsTwoWithOneLineOnStderr) {
    const fs::path path = bad_cases_dir / (GetParam() + ".toml");
    std::ifstream file(path);
    std::string first_line;
    std::getline(file, first_line);
    const std::string fragment = first_line.substr(std::string("# expect: ").size());
    expect_bad_input(run_cli({"probe", path.string()}), path.string());
    expect_bad_input(run_cli({"probe", path.string(), "--json"}), fragment);
}

INSTANTIATE_TEST_SUITE_P(CaseFiles, CliBadCase, ::testing::ValuesIn(bad_case_names()),
                         [](const auto& info) { return info.param; });

TEST(CliProbe, VersionAndHelpSucceed) {
    const Outcome version = run_cli({"--version"});
    EXPECT_EQ(version.status, 0);
    EXPECT_NE(version.out.find("mesotherm 0."), std::string::npos) << version.out;
    const Outcome help = run_cli({"--help"});
    EXPECT_EQ(help.status, 0);
    EXPECT_NE(help.out.find("probe"), std::string::npos) << help.out;
    const Outcome probe_help = run_cli({"probe", "--help"});
    EXPECT_EQ(probe_help.status, 0);
    EXPECT_NE(probe_help.out.find("--temperature"), std::string::npos) << probe_help.out;
}

TEST(CliProbe, UsageErrorsAreBadInput) {
    expect_bad_input(run_cli({}), "subcommand");
    expect_bad_input(run_cli({"probe"}), "case");
    expect_bad_input(run_cli({"probe", example, "--no-such-option"}), "--no-such-option");
    expect_bad_input(run_cli({"probe", example, "--temperature", "-1"}), "--temperature: must be >= 0");
    expect_bad_input(run_cli({"probe", "/nonexistent/case.toml"}), "/nonexistent/case.toml: cannot open case file");
}

TEST(CliProbe, BadOverridesAreBadInput) {
    expect_bad_input(run_cli({"probe", example, "--set", "system.spacing"}), "bad --set 'system.spacing'");
    expect_bad_input(run_cli({"probe", example, "--set", "system.cells=[1,"}), "not valid TOML");
    expect_bad_input(run_cli({"probe", example, "--set", "system.mass=0"}),
                     "system.mass (from --set system.mass=0): must be > 0");
    expect_bad_input(run_cli({"probe", "--set", "potential.kernel_radius=0.9", example}),
                     "potential.kernel_radius (from --set potential.kernel_radius=0.9): must be > 1");
}

TEST(CliProbe, TableNamesEveryQuantity) {
    const Outcome outcome = run_cli({"probe", example});
    ASSERT_EQ(outcome.status, 0) << outcome.err;
    EXPECT_EQ(outcome.err, "");
    for (const char* word : {"spacing", "kernel exponent", "energy", "bulk modulus", "shear modulus",
                             "pair", "many-body", "mixed", "surface energy", "close-packed row (10)",
                             "surface energy, liquid", "surface energy (at T)",
                             "melting temperature", "melting range", "latent heat", "heat conductivity",
                             "diffusivity", "shear viscosity"})
        EXPECT_NE(outcome.out.find(word), std::string::npos) << word << " missing from:\n" << outcome.out;
}

TEST(CliProbe, JsonHasEveryKeyAndTheCaseTemperature) {
    const auto values = probe_json({});
    const std::vector<std::string> keys = {"temperature", "spacing", "energy_pair", "energy_many",
                                           "kernel_exponent", "bulk_pair", "bulk_many", "bulk_mix",
                                           "shear_pair", "shear_many", "shear_mix",
                                           "surface_energy", "surface_energy_unrelaxed",
                                           "liquid_surface_energy", "liquid_surface_energy_unrelaxed",
                                           "surface_energy_at_temperature",
                                           "melting_temperature", "solidus", "liquidus", "latent_heat",
                                           "latent_heat_per_mass", "heat_capacity_per_volume", "conductivity",
                                           "thermal_diffusivity", "dissipation_weight", "shear_viscosity",
                                           "bulk_viscosity", "kinematic_viscosity"};
    EXPECT_EQ(values.size(), keys.size());
    for (const std::string& key : keys) {
        ASSERT_EQ(values.count(key), 1u) << key;
        EXPECT_TRUE(std::isfinite(values.at(key))) << key;
    }
    EXPECT_EQ(values.at("temperature"), 0.1);  // [system] temperature of the example
    EXPECT_EQ(probe_json({"--temperature", "0.3"}).at("temperature"), 0.3);
}

// Affine moduli at r0 are linear in the energy, so with constant mixing the mixed modulus is
// alpha * pair + (1 - alpha) * many-body; this also shows --set reaches the potential and
// that the numbers are printed to full precision.
TEST(CliProbe, ConstantMixingModuliAreTheWeightedSum) {
    const double alpha = 0.3;
    const auto values = probe_json({"--set", "potential.mixing=constant", "--set", "potential.alpha=0.3"});
    for (const std::string part : {"bulk", "shear"}) {
        const double expected = alpha * values.at(part + "_pair") + (1 - alpha) * values.at(part + "_many");
        EXPECT_NEAR(values.at(part + "_mix"), expected, 1e-12 * std::abs(expected)) << part;
    }
}

// Energies and moduli scale with V0 at fixed r0; the spacing and kernel exponent do not.
TEST(CliProbe, DoublingV0DoublesEnergiesAndModuli) {
    const auto base = probe_json({});
    const auto doubled = probe_json({"--set", "potential.V0=2"});
    for (const char* key : {"spacing", "kernel_exponent"})
        EXPECT_NEAR(doubled.at(key), base.at(key), 1e-9 * std::abs(base.at(key))) << key;
    for (const char* key : {"energy_pair", "energy_many", "bulk_pair", "bulk_many", "bulk_mix",
                            "shear_pair", "shear_mix"})
        EXPECT_NEAR(doubled.at(key), 2 * base.at(key), 1e-9 * std::abs(base.at(key))) << key;
}

}  // namespace

namespace {

// docs/theory.md, Part I section 2: with the calibrated kernel and a nearest-neighbour pair range (the
// example's cutoff) the many-body "liquid" has the bulk modulus of the pair solid and no shear.
// The example's [potential] section in a periodic fcc case (the example itself is 2D and its
// groups have 2D vectors, so it cannot simply be switched to 3D with --set).
std::string fcc_case_with_example_potential() {
    const std::string text = slurp(example);
    const std::size_t start = text.find("[potential]");
    const std::size_t end = text.find("\n[", start + 1);
    const fs::path path = mesotherm::testing::process_scratch("mesotherm_cli_") / "probe_fcc.toml";
    std::ofstream file(path);
    file << "[system]\nlattice = \"fcc\"\ncells = [3, 3, 3]\n\n" << text.substr(start, end - start) << "\n";
    return path.string();
}

TEST(CliProbe, LiquidHasTheSolidsBulkModulusAndNoShear) {
    for (const std::string& probed : {example, fcc_case_with_example_potential()}) {
        const Outcome outcome = run_cli({"probe", probed, "--json"});
        ASSERT_EQ(outcome.status, 0) << outcome.err;
        std::map<std::string, std::string> strings;
        const auto values = parse_flat_json(outcome.out, &strings);
        EXPECT_NEAR(values.at("bulk_many"), values.at("bulk_pair"), 1e-9 * values.at("bulk_pair"));
        EXPECT_NEAR(values.at("shear_many"), 0.0, 1e-9 * values.at("shear_pair"));
        EXPECT_GT(values.at("shear_pair"), 0.0);
    }
}

// The material constants of the example (nearest-neighbour LJ, first-order mixing at Tm = 0.45,
// width 0.05, kappa = 2, c = 1, unit mass): the closed forms of docs/theory.md, Part I section 5.
TEST(CliProbe, MaterialConstantsOfTheExampleAreTheClosedForms) {
    std::map<std::string, std::string> strings;
    const auto values = probe_json({}, &strings);
    EXPECT_NEAR(values.at("surface_energy"), 1.0, 1e-12);  // 2 broken bonds of V0 per r0 of row, two faces
    EXPECT_EQ(strings.at("surface_plane"), "hex close-packed row (10), normal to y");
    EXPECT_NEAR(values.at("melting_temperature"), 0.45, 1e-9);
    EXPECT_NEAR(values.at("solidus"), 0.425, 1e-12);
    EXPECT_NEAR(values.at("liquidus"), 0.475, 1e-12);
    EXPECT_NEAR(values.at("latent_heat"), 0.0, 1e-12);  // V*(n0) = (Z/2)(-V0): the nn pair solid's energy
    EXPECT_NEAR(values.at("thermal_diffusivity"), 2.0 * 6.0 / 4.0, 1e-12);  // kappa Z r0^2 / (2 D c)
    // Per unit mass scales with 1/m; the diffusivity with kappa / c.
    const auto heavy = probe_json({"--set", "system.mass=4", "--set", "potential.pair_cutoff=2.5",
                                   "--set", "heat.capacity=2"});
    EXPECT_GT(heavy.at("latent_heat"), 0.1);
    EXPECT_NEAR(heavy.at("latent_heat_per_mass"), heavy.at("latent_heat") / 4.0, 1e-15);
    EXPECT_NEAR(heavy.at("conductivity"), heavy.at("thermal_diffusivity") * heavy.at("heat_capacity_per_volume"),
                1e-12);
}

// A constant pair weight never melts: the melting figures are null in JSON, not made up.
TEST(CliProbe, ConstantMixingHasNoMeltingTemperature) {
    const auto values = probe_json({"--set", "potential.mixing=constant"});
    EXPECT_TRUE(std::isnan(values.at("melting_temperature")));
    EXPECT_TRUE(std::isnan(values.at("latent_heat")));
    EXPECT_TRUE(std::isfinite(values.at("surface_energy")));
}

// The surface energy at the probed T: the pair solid's below the example's solidus, and null in
// JSON where nothing is bound at that T (Ostermeyer's pair above its Tc), not a made-up figure.
TEST(CliProbe, SurfaceEnergyAtTheTemperatureIsTheSolidsBelowTheSolidusAndNullWhenUnbound) {
    EXPECT_NEAR(probe_json({"--temperature", "0.3"}).at("surface_energy_at_temperature"), 1.0, 1e-9);
    const auto unbound = probe_json({"--set", "potential.pair=\"ostermeyer\"", "--set", "potential.mixing=\"constant\"",
                                     "--set", "potential.Tc=0.4", "--temperature", "0.6"});
    EXPECT_TRUE(std::isnan(unbound.at("spacing")));
    EXPECT_TRUE(std::isnan(unbound.at("surface_energy_at_temperature")));
    EXPECT_NEAR(unbound.at("surface_energy"), 1.0, 1e-9);  // the T = 0 figure stays
}

}  // namespace
