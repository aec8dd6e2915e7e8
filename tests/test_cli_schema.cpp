// `mesotherm resolve` prints the case as run with every option resolved; the hidden
// `mesotherm schema` prints, checks and regenerates the option tables of docs/case-files.md.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_files.hpp"

#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/case_schema.hpp"

namespace mesotherm {
namespace {

namespace fs = std::filesystem;

const fs::path source_dir = MESOTHERM_SOURCE_DIR;
const std::string example = (source_dir / "examples" / "melting-slab.toml").string();
const fs::path docs = source_dir / "docs" / "case-files.md";

struct Outcome {
    int status = -1;
    std::string out;
    std::string err;
};

Outcome run_cli(const std::vector<std::string>& args) {
    const fs::path dir = mesotherm::testing::process_scratch("mesotherm_cli_schema_");
    const fs::path out = dir / "stdout", err = dir / "stderr";
    std::string command = mesotherm::testing::shell_quoted(MESOTHERM_CLI_PATH);
    for (const std::string& arg : args) command += " " + mesotherm::testing::shell_quoted(arg);
    command += " >" + mesotherm::testing::shell_quoted(out.string()) + " 2>" +
               mesotherm::testing::shell_quoted(err.string());
    const int raw = std::system(command.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, mesotherm::testing::slurp(out), mesotherm::testing::slurp(err)};
}

TEST(CliResolve, PrintsTheResolvedCaseWithOverrides) {
    const Outcome outcome = run_cli({"resolve", example, "--set", "integrator.rtol=1e-7", "--set", "run.output=x/y.h5"});
    ASSERT_EQ(outcome.status, 0) << outcome.err;
    EXPECT_EQ(outcome.out, resolved_case_text(load_case(example, {"integrator.rtol=1e-7", "run.output=\"x/y.h5\""})));
    EXPECT_NE(outcome.out.find("\nrtol = 1e-07\n"), std::string::npos) << outcome.out;
    EXPECT_NE(outcome.out.find("\noutput = \"x/y.h5\"\n"), std::string::npos) << outcome.out;
    EXPECT_NE(outcome.out.find("\nskin = 0.3\n"), std::string::npos) << "defaults are written out: " << outcome.out;
}

TEST(CliResolve, BadInputIsOneLineAndStatusTwo) {
    const Outcome outcome = run_cli({"resolve", example, "--set", "integrator.skin=0"});
    EXPECT_EQ(outcome.status, 2);
    EXPECT_NE(outcome.err.find("mesotherm: error: " + example + ": integrator.skin (from --set integrator.skin=0): must be > 0"),
              std::string::npos)
        << outcome.err;
    EXPECT_TRUE(outcome.out.empty());
}

TEST(CliSchema, PrintsOneSectionAndChecksTheDocs) {
    const Outcome heat = run_cli({"schema", "--section", "heat"});
    ASSERT_EQ(heat.status, 0) << heat.err;
    EXPECT_EQ(heat.out, case_options_markdown("heat"));
    EXPECT_EQ(run_cli({"schema", "--section", "nosuch"}).status, 2);
    const Outcome check = run_cli({"schema", "--check", docs.string()});
    EXPECT_EQ(check.status, 0) << check.err;
}

TEST(CliSchema, UpdateRegeneratesAStaleTableAndCheckSaysHow) {
    const fs::path stale = mesotherm::testing::process_scratch("mesotherm_cli_schema_") / "stale.md";
    {
        std::ofstream file(stale);
        file << "# Options\n\n<!-- schema:begin run -->\n| key | old |\n<!-- schema:end -->\n\nend\n";
    }
    const Outcome check = run_cli({"schema", "--check", stale.string()});
    EXPECT_EQ(check.status, 1);
    EXPECT_NE(check.err.find("mesotherm schema --update " + stale.string()), std::string::npos) << check.err;
    ASSERT_EQ(run_cli({"schema", "--update", stale.string()}).status, 0);
    EXPECT_EQ(mesotherm::testing::slurp(stale),
              "# Options\n\n<!-- schema:begin run -->\n" + case_options_markdown("run") + "<!-- schema:end -->\n\nend\n");
    EXPECT_EQ(run_cli({"schema", "--check", stale.string()}).status, 0);
}

TEST(CliSchema, IsNotListedInHelpButResolveIs) {
    const Outcome help = run_cli({"--help"});
    EXPECT_NE(help.out.find("resolve"), std::string::npos) << help.out;
    EXPECT_EQ(help.out.find("schema"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace mesotherm
