// Case-file reading: good cases fill the structs; every bad case in tests/data/cases gives
// one mesotherm::Error naming the file, the key and the problem (its "# expect:" line).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_files.hpp"

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"

namespace mesotherm {
namespace {

namespace fs = std::filesystem;

const fs::path bad_cases_dir = fs::path(MESOTHERM_SOURCE_DIR) / "tests" / "data" / "cases";

std::vector<std::string> bad_case_names() { return mesotherm::testing::toml_stems(bad_cases_dir); }

// The fragment after "# expect: " on the file's first line.
std::string expected_fragment(const fs::path& path) {
    std::ifstream file(path);
    std::string first_line;
    std::getline(file, first_line);
    const std::string marker = "# expect: ";
    EXPECT_EQ(first_line.rfind(marker, 0), 0u) << path << " must start with '" << marker << "'";
    return first_line.size() > marker.size() ? first_line.substr(marker.size()) : std::string();
}

// The message of the mesotherm::Error thrown by @p action, or "" when none was thrown.
template <class Action>
std::string error_message(Action action) {
    try {
        action();
    } catch (const Error& error) {
        return error.what();
    }
    return "";
}

Case parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
    return parse_case(text, "test.toml", overrides);
}

std::string parse_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
    return error_message([&] { parse(text, overrides); });
}

class BadCaseFile : public ::testing::TestWithParam<std::string> {};

TEST_P(BadCaseFile, GivesOneLineErrorNamingFileAndKey) {
    const fs::path path = bad_cases_dir / (GetParam() + ".toml");
    const std::string fragment = expected_fragment(path);
    ASSERT_FALSE(fragment.empty());
    const std::string message = error_message([&] { load_case(path.string()); });
    ASSERT_FALSE(message.empty()) << path << " was accepted";
    EXPECT_EQ(message.rfind(path.string(), 0), 0u) << "message must start with the file: " << message;
    EXPECT_NE(message.find(fragment), std::string::npos)
        << "expected '" << fragment << "' in: " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "message must be one line: " << message;
}

INSTANTIATE_TEST_SUITE_P(CaseFiles, BadCaseFile, ::testing::ValuesIn(bad_case_names()),
                         [](const auto& info) { return info.param; });

TEST(CaseFile, ThereAreAtLeastTwelveBadInputCases) { EXPECT_GE(bad_case_names().size(), 12u); }

TEST(CaseFile, EmptyTextGivesTheDocumentedDefaults) {
    const Case c = parse("");
    const PotentialParams defaults;
    EXPECT_EQ(c.system.dimension, 2);
    EXPECT_EQ(c.system.lattice.kind, LatticeKind::Hex);
    EXPECT_EQ(c.system.lattice.cells[0], 10);
    EXPECT_EQ(c.system.lattice.cells[1], 10);
    EXPECT_EQ(c.system.lattice.cells[2], 1);
    EXPECT_DOUBLE_EQ(c.system.lattice.spacing, defaults.r0);
    EXPECT_EQ(c.system.lattice.boundary[0], Boundary::Periodic);
    EXPECT_DOUBLE_EQ(c.system.mass, 1.0);
    EXPECT_DOUBLE_EQ(c.system.temperature, 0.0);
    EXPECT_DOUBLE_EQ(c.potential.kernel_radius, defaults.kernel_radius);
    EXPECT_EQ(c.potential.pair, PairForm::LennardJones);
    EXPECT_EQ(c.potential.exponents, ManyBodyExponents::Calibrated);
    EXPECT_EQ(c.potential.mixing, MixingMode::Constant);
}

TEST(CaseFile, ReadsEveryKeyOfAFullCase) {
    const Case c = parse(R"(
[system]
dimension = 3
lattice = "sc"
cells = [3, 4, 5]
spacing = 1.25
boundary = ["periodic", "free", "periodic"]
mass = 2.5
temperature = 0.3

[potential]
V0 = 2.0
r0 = 1.5
pair = "ostermeyer"
pair_cutoff = 2.2
kernel_radius = 1.8
exponents = "paper"
mixing = "first-order"
alpha = 0.25
Tc = 1.4
Tm = 0.6
width = 0.02
)");
    EXPECT_EQ(c.system.dimension, 3);
    EXPECT_EQ(c.system.lattice.kind, LatticeKind::SimpleCubic);
    EXPECT_EQ(c.system.lattice.cells, (std::array<int, 3>{3, 4, 5}));
    EXPECT_DOUBLE_EQ(c.system.lattice.spacing, 1.25);
    EXPECT_EQ(c.system.lattice.boundary[1], Boundary::Free);
    EXPECT_EQ(c.system.lattice.boundary[2], Boundary::Periodic);
    EXPECT_DOUBLE_EQ(c.system.mass, 2.5);
    EXPECT_DOUBLE_EQ(c.system.temperature, 0.3);
    EXPECT_DOUBLE_EQ(c.potential.V0, 2.0);
    EXPECT_DOUBLE_EQ(c.potential.r0, 1.5);
    EXPECT_EQ(c.potential.pair, PairForm::Ostermeyer);
    EXPECT_DOUBLE_EQ(c.potential.pair_cutoff, 2.2);
    EXPECT_DOUBLE_EQ(c.potential.kernel_radius, 1.8);
    EXPECT_EQ(c.potential.exponents, ManyBodyExponents::Paper);
    EXPECT_EQ(c.potential.mixing, MixingMode::FirstOrder);
    EXPECT_DOUBLE_EQ(c.potential.alpha, 0.25);
    EXPECT_DOUBLE_EQ(c.potential.Tc, 1.4);
    EXPECT_DOUBLE_EQ(c.potential.Tm, 0.6);
    EXPECT_DOUBLE_EQ(c.potential.width, 0.02);
}

const char* const full_run_case = R"(
[system]
cells = [6, 4]
boundary = ["periodic", "free"]
temperature = 0.2
thermal_velocity = {temperature = 0.05, seed = 11}

[dissipation]
eta = 3.5
zeta = 0.25
radius = 2.5
weight = "unit"

[heat]
capacity = 2.0
conductivity = 0.7
radius = 1.8
heating = "paper"
closure = "consistent"

[[group]]
name = "floor"
region = {hi = [inf, 0.5]}
velocity = [0.0, 0.0]
temperature = 0.9

[[group]]
name = "top"
region = {lo = [-inf, 5.0]}
force = [0.5, -0.25]

[integrator]
method = "arkode-imex"
linear_solver = "gmres"
rtol = 1e-7
atol = {position = 1e-9, velocity = 2e-9, temperature = 3e-9}
max_steps = 500
initial_step = 1e-4
max_step = 0.5

[run]
t_end = 3.5
output_interval = 0.25
output = "out/run.h5"
checkpoint_interval = 1.0
checkpoint = "out/ck.h5"
forces = true
)";

TEST(CaseFile, ReadsEveryKeyOfTheRunSections) {
    const Case c = parse(full_run_case);
    EXPECT_TRUE(c.model.dissipation_enabled);
    EXPECT_DOUBLE_EQ(c.model.dissipation.eta, 3.5);
    EXPECT_DOUBLE_EQ(c.model.dissipation.zeta, 0.25);
    EXPECT_DOUBLE_EQ(c.model.dissipation.radius, 2.5);
    EXPECT_EQ(c.model.dissipation.weight, DissipationWeight::Unit);
    EXPECT_DOUBLE_EQ(c.model.heat.capacity, 2.0);
    EXPECT_DOUBLE_EQ(c.model.heat.conductivity, 0.7);
    EXPECT_DOUBLE_EQ(c.model.heat.radius, 1.8);
    EXPECT_EQ(c.model.heat.heating, HeatingMode::Paper);
    EXPECT_EQ(c.model.heat.closure, HeatClosure::Consistent);
    ASSERT_EQ(c.groups.size(), 2u);
    ASSERT_EQ(c.model.conditions.size(), 2u);
    const GroupCondition& floor = c.model.conditions[0];
    EXPECT_EQ(floor.group, "floor");
    EXPECT_TRUE(floor.hold_velocity);
    EXPECT_TRUE(floor.hold_temperature);
    EXPECT_DOUBLE_EQ(floor.temperature, 0.9);
    EXPECT_DOUBLE_EQ(c.groups[0].region.hi[1], 0.5);
    EXPECT_LT(c.groups[0].region.lo[0], -1e299);
    const GroupCondition& top = c.model.conditions[1];
    EXPECT_FALSE(top.hold_velocity);
    EXPECT_FALSE(top.hold_temperature);
    EXPECT_DOUBLE_EQ(top.force[0], 0.5);
    EXPECT_DOUBLE_EQ(top.force[1], -0.25);
    EXPECT_EQ(c.integrator.method, Method::ArkodeImex);
    EXPECT_EQ(c.integrator.linear_solver, LinearSolver::Gmres);
    EXPECT_DOUBLE_EQ(c.integrator.rtol, 1e-7);
    EXPECT_DOUBLE_EQ(c.integrator.atol_position, 1e-9);
    EXPECT_DOUBLE_EQ(c.integrator.atol_velocity, 2e-9);
    EXPECT_DOUBLE_EQ(c.integrator.atol_temperature, 3e-9);
    EXPECT_EQ(c.integrator.max_steps, 500);
    EXPECT_DOUBLE_EQ(c.integrator.initial_step, 1e-4);
    EXPECT_DOUBLE_EQ(c.integrator.max_step, 0.5);
    EXPECT_DOUBLE_EQ(c.run.t_end, 3.5);
    EXPECT_DOUBLE_EQ(c.run.output_interval, 0.25);
    EXPECT_EQ(c.run.output, "out/run.h5");
    EXPECT_DOUBLE_EQ(c.run.checkpoint_interval, 1.0);
    EXPECT_EQ(c.run.checkpoint, "out/ck.h5");
    EXPECT_TRUE(c.run.write_forces);
}

TEST(CaseFile, DefaultsOfTheRunSections) {
    const Case c = parse("");
    EXPECT_FALSE(c.model.dissipation_enabled);
    EXPECT_EQ(c.model.heat.conductivity, 0.0);
    EXPECT_TRUE(c.groups.empty());
    EXPECT_EQ(c.integrator.method, Method::CvodeBdf);
    EXPECT_EQ(c.run.output, "results/test.h5");
    EXPECT_TRUE(parse("[dissipation]\n").model.dissipation_enabled);
    EXPECT_FALSE(parse("[dissipation]\nenabled = false\n").model.dissipation_enabled);
    const Case one_atol = parse("[integrator]\natol = 1e-6\n");
    EXPECT_EQ(one_atol.integrator.atol_velocity, 1e-6);
    EXPECT_EQ(one_atol.integrator.atol_temperature, 1e-6);
}

// The as-run text reproduces the case, overrides included, and records the resolved output.
TEST(CaseFile, RunTextParsesBackToTheSameCase) {
    const Case c = parse(full_run_case, {"dissipation.eta=7.25", "run.t_end=0.1"});
    EXPECT_DOUBLE_EQ(c.model.dissipation.eta, 7.25);
    const Case again = parse(c.run_text);
    EXPECT_DOUBLE_EQ(again.model.dissipation.eta, 7.25);
    EXPECT_DOUBLE_EQ(again.run.t_end, 0.1);
    EXPECT_EQ(again.run_text, c.run_text);
    EXPECT_EQ(again.groups.size(), 2u);
    EXPECT_EQ(again.integrator.method, Method::ArkodeImex);
    const System a = build_system(c), b = build_system(again);
    EXPECT_EQ(a.positions(), b.positions());
    EXPECT_EQ(a.velocities(), b.velocities());
    // Numbers at their shortest round-trip text (a number option written as a float), strings
    // are escaped, and every option is written, defaults included (resolved_case_text).
    const Case plain = parse("[potential]\nTm = 0.45\nV0 = 2\n\n[run]\noutput = \"a \\\"b\\\".h5\"\n");
    EXPECT_NE(plain.run_text.find("Tm = 0.45\n"), std::string::npos) << plain.run_text;
    EXPECT_NE(plain.run_text.find("V0 = 2.0\n"), std::string::npos) << plain.run_text;
    EXPECT_NE(plain.run_text.find("kernel_radius = 2.0\n"), std::string::npos) << plain.run_text;
    EXPECT_EQ(parse(plain.run_text).run.output, "a \"b\".h5");
    // A defaulted output is written into the text, so re-reading under another name keeps it.
    EXPECT_NE(parse("").run_text.find("results/test.h5"), std::string::npos);
}

TEST(CaseFile, BuildSystemAppliesTemperatureThermalVelocitiesAndGroups) {
    const Case c = parse(full_run_case);
    const System system = build_system(c);
    ASSERT_EQ(system.size(), 48);
    EXPECT_TRUE((system.temperatures().array() == 0.2).all());
    // Zero total momentum, kinetic temperature (1/N) sum m v^2 = D T.
    const Vector momentum = system.velocities() * system.masses();
    EXPECT_LT(momentum.norm(), 1e-12);
    const double twice_kinetic = (system.velocities().colwise().squaredNorm().transpose().cwiseProduct(system.masses())).mean();
    EXPECT_NEAR(twice_kinetic, 2 * 0.05, 1e-12);
    // Hex rows at y = 0, 0.866, ...: the floor is the bottom row of 6 particles, the top the
    // rows above y = 5 (y = 5.196 and 6.062).
    EXPECT_EQ(system.group("floor").members.size(), 6u);
    EXPECT_EQ(system.group("top").members.size(), 12u);
    for (int i : system.group("top").members) EXPECT_GE(system.positions()(1, i), 5.0);
    // A different seed, different velocities; the same seed, the same.
    const System same = build_system(parse(full_run_case));
    EXPECT_EQ(same.velocities(), system.velocities());
    const System other = build_system(parse(full_run_case, {"system.thermal_velocity={temperature = 0.05, seed = 12}"}));
    EXPECT_GT((other.velocities() - system.velocities()).norm(), 0.1);
    // By speed: RMS speed as asked.
    const System by_speed = build_system(parse(full_run_case, {"system.thermal_velocity={speed = 0.3}"}));
    EXPECT_NEAR(std::sqrt(by_speed.velocities().colwise().squaredNorm().mean()), 0.3, 1e-12);
}

TEST(CaseFile, OverlapErrorNamesBothParticlesAndTheFile) {
    const std::string message = parse_error("[system]\nspacing = 0.3\n");
    EXPECT_NE(message.find("test.toml: system: particles 0 and 1 overlap"), std::string::npos) << message;
}

TEST(CaseFile, DimensionAndLatticeDefaultFromEachOther) {
    EXPECT_EQ(parse("[system]\ndimension = 3\n").system.lattice.kind, LatticeKind::Fcc);
    const Case square = parse("[system]\nlattice = \"square\"\n");
    EXPECT_EQ(square.system.dimension, 2);
    const Case fcc = parse("[system]\nlattice = \"fcc\"\n");
    EXPECT_EQ(fcc.system.dimension, 3);
    EXPECT_EQ(fcc.system.lattice.cells, (std::array<int, 3>{5, 5, 5}));
}

TEST(CaseFile, SpacingDefaultsToR0AndIntegersCountAsNumbers) {
    const Case c = parse("[potential]\nr0 = 2\n");
    EXPECT_DOUBLE_EQ(c.potential.r0, 2.0);
    EXPECT_DOUBLE_EQ(c.system.lattice.spacing, 2.0);
}

TEST(CaseFile, TheDefaultExampleParses) {
    const fs::path example = fs::path(MESOTHERM_SOURCE_DIR) / "examples" / "melting-slab.toml";
    const Case c = load_case(example.string());
    EXPECT_EQ(c.name, example.string());
    EXPECT_EQ(c.system.dimension, 2);
    EXPECT_EQ(c.system.lattice.kind, LatticeKind::Hex);
    EXPECT_GT(c.system.temperature, 0.0);
    EXPECT_NE(c.source_text.find("[potential]"), std::string::npos);
}

TEST(CaseFile, OverridesReplaceAndAddKeys) {
    const Case c = parse("[system]\nspacing = 1.0\n",
                         {"system.spacing=1.1", "system.cells=[3, 7]", "potential.mixing=linear",
                          "system.lattice='square'"});
    EXPECT_DOUBLE_EQ(c.system.lattice.spacing, 1.1);
    EXPECT_EQ(c.system.lattice.cells[1], 7);
    EXPECT_EQ(c.system.lattice.kind, LatticeKind::Square);
    EXPECT_EQ(c.potential.mixing, MixingMode::Linear);
    EXPECT_EQ(c.source_text, "[system]\nspacing = 1.0\n");
    EXPECT_NE(c.annotated_text().find("#   system.spacing=1.1"), std::string::npos);
}

TEST(CaseFile, LaterOverrideWins) {
    EXPECT_DOUBLE_EQ(parse("", {"system.mass=2", "system.mass=3"}).system.mass, 3.0);
}

TEST(CaseFile, BadOverridesAreNamed) {
    EXPECT_NE(parse_error("", {"system.spacing"}).find("test.toml: bad --set 'system.spacing': expected section.key=value"),
              std::string::npos);
    EXPECT_NE(parse_error("", {"spacing=1"}).find("bad --set 'spacing=1': the key must be section.key"),
              std::string::npos);
    EXPECT_NE(parse_error("", {"system.cells=[1,"}).find("bad --set 'system.cells=[1,': the value is not valid TOML"),
              std::string::npos);
    EXPECT_NE(parse_error("", {"system.mass="}).find("the value is empty"), std::string::npos);
}

TEST(CaseFile, ErrorsInOverridesPointAtTheOverride) {
    const std::string range = parse_error("[system]\nspacing = 1.0\n", {"system.spacing=-1"});
    EXPECT_NE(range.find("test.toml: system.spacing (from --set system.spacing=-1): must be > 0, got -1"),
              std::string::npos) << range;
    const std::string unknown = parse_error("", {"system.spaceing=1"});
    EXPECT_NE(unknown.find("system.spaceing (from --set system.spaceing=1): unknown key"), std::string::npos)
        << unknown;
    EXPECT_NE(parse_error("", {"heat.kappa=1"}).find("heat.kappa (from --set heat.kappa=1): unknown key"),
              std::string::npos);
    EXPECT_NE(parse_error("", {"system.lattice=cubic"}).find("unknown lattice 'cubic'"), std::string::npos);
}

TEST(CaseFile, ErrorNamesTheLineOfTheBadValue) {
    const std::string message = parse_error("# comment\n[system]\nlattice = \"hex\"\n\nmass = -2\n");
    EXPECT_EQ(message.rfind("test.toml:5: system.mass: must be > 0, got -2", 0), 0u) << message;
}

TEST(CaseFile, UnknownKeyListsTheKnownOnes) {
    const std::string message = parse_error("[potential]\nkernel = 2\n");
    EXPECT_NE(message.find("potential.kernel: unknown key"), std::string::npos) << message;
    EXPECT_NE(message.find("kernel_radius"), std::string::npos) << message;
}

TEST(CaseFile, MissingFileIsNamed) {
    const std::string message = error_message([] { load_case("/nonexistent/case.toml"); });
    EXPECT_EQ(message, "/nonexistent/case.toml: cannot open case file");
}


// Debian's toml11 3.7 reads past its buffer on a literal string holding invalid UTF-8 (found by
// fuzz_case_file; tests/data/cases/invalid_utf8_*.toml are the saved inputs): such text must
// be refused before toml11 sees it, whatever string form or position holds the bad bytes.
TEST(CaseFile, InvalidUtf8IsRefusedWithLineAndByte) {
    EXPECT_NE(parse_error("[run]\noutput = 'a\xff.h5'\n").find("test.toml:2: malformed TOML: byte 0xFF at offset 17 is not valid UTF-8"),
              std::string::npos);
    EXPECT_NE(parse_error("[run]\noutput = '''\nx\xc3'''\n").find("test.toml:3: malformed TOML: byte 0xC3"), std::string::npos);
    EXPECT_NE(parse_error("'\xe0\x80\x80' = 1\n").find("byte 0xE0 at offset 1"), std::string::npos) << "overlong form";
    EXPECT_NE(parse_error("# \xed\xa0\x80\n").find("byte 0xED"), std::string::npos) << "surrogate";
    EXPECT_NE(parse_error("# \xf4\x90\x80\x80\n").find("byte 0xF4"), std::string::npos) << "above U+10FFFF";
    EXPECT_NE(parse_error("# \xe2\x82").find("byte 0xE2"), std::string::npos) << "cut short at the end";
}

TEST(CaseFile, WellFormedUtf8IsAccepted) {
    // Two-, three- and four-byte sequences in comments and literal strings.
    EXPECT_EQ(parse_error("# \xc3\xbc \xe2\x82\xac \xf0\x9d\x84\x9e\n[run]\noutput = 'caf\xc3\xa9-\xf0\x9d\x84\x9e.h5'\n"), "");
}

TEST(CaseFile, InvalidUtf8InAnOverrideIsNamed) {
    EXPECT_NE(parse_error("", {"run.output='a\xff'"}).find("bad --set 'run.output='a\xff'': the value is not valid UTF-8"),
              std::string::npos);
}


// toml11 recurses once per level of nested arrays and inline tables and overflowed the stack on
// about 1500 levels (fuzz_case_file; tests/data/cases/nested_too_deep.toml is its input).
TEST(CaseFile, NestingDeeperThanTheLimitIsRefusedAndBracketsInStringsDoNotCount) {
    const std::string deep = "[system]\ncells = " + std::string(65, '[') + std::string(65, ']') + "\n";
    EXPECT_NE(parse_error(deep).find("test.toml:2: malformed TOML: arrays or inline tables nested deeper than 64 levels"),
              std::string::npos);
    const std::string brackets(200, '[');
    for (const std::string& text : {"[run]\noutput = '" + brackets + "'\n", "[run]\noutput = \"\\\"" + brackets + "\"\n",
                                    "[run]\noutput = \'\'\'\n" + brackets + "\'\'\'\n", "# " + brackets + "\n[run]\n"}) {
        EXPECT_EQ(parse_error(text).find("nested deeper"), std::string::npos) << text;
    }
    EXPECT_NE(parse_error("", {"system.cells=" + std::string(70, '[')}).find("the value is nested too deep"),
              std::string::npos);
}

}  // namespace
}  // namespace mesotherm
