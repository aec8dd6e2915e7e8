// `mesotherm compare` end to end: a sweep over the stiff example writes a CSV with one row per
// run, errors that shrink with the tolerance, a cached reference, and exit 2 on bad specs.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_files.hpp"

namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& word) { return mesotherm::testing::shell_quoted(word); }

struct Outcome {
    int status = -1;
    std::string out;
};

fs::path scratch() { return mesotherm::testing::process_scratch("mesotherm_compare_"); }

Outcome run_cli(const std::vector<std::string>& args) {
    const fs::path out = scratch() / "stdout";
    std::string command = "cd " + quoted(scratch().string()) + " && " + quoted(MESOTHERM_CLI_PATH);
    for (const std::string& arg : args) command += " " + quoted(arg);
    command += " >" + quoted(out.string()) + " 2>&1";
    const int raw = std::system(command.c_str());
    std::ifstream file(out);
    std::ostringstream text;
    text << file.rdbuf();
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, text.str()};
}

std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
    std::vector<std::vector<std::string>> rows;
    std::ifstream file(path);
    std::string line;
    while (std::getline(file, line)) {
        std::vector<std::string> cells;
        std::stringstream s(line);
        std::string cell;
        while (std::getline(s, cell, ',')) cells.push_back(cell);
        rows.push_back(cells);
    }
    return rows;
}

const std::string example = std::string(MESOTHERM_SOURCE_DIR) + "/examples/viscous-squeeze.toml";

TEST(CliCompare, WritesOneRowPerRunWithErrorsShrinkingWithTolerance) {
    const fs::path csv = scratch() / "sweep.csv";
    const fs::path cache = scratch() / "reference.h5";
    const std::vector<std::string> args = {"compare", example, "--methods", "cvode-bdf,arkode-imex",
                                           "--rtol", "1e-3,1e-6", "--reference-rtol", "1e-9",
                                           "--csv", csv.string(), "--reference-cache", cache.string(),
                                           "--set", "run.t_end=0.2"};
    const Outcome first = run_cli(args);
    ASSERT_EQ(first.status, 0) << first.out;
    const auto rows = read_csv(csv);
    ASSERT_EQ(rows.size(), 5u) << first.out;  // header + 2 methods x 2 tolerances
    std::size_t error_column = 0;
    for (std::size_t k = 0; k < rows[0].size(); ++k)
        if (rows[0][k] == "position_error") error_column = k;
    ASSERT_GT(error_column, 0u);
    // Rows come method by method, loose tolerance first.
    EXPECT_LT(std::stod(rows[2][error_column]), std::stod(rows[1][error_column]));
    EXPECT_LT(std::stod(rows[4][error_column]), std::stod(rows[3][error_column]));
    EXPECT_TRUE(fs::exists(cache));
    const Outcome second = run_cli(args);
    ASSERT_EQ(second.status, 0) << second.out;
    EXPECT_NE(second.out.find("read from cache"), std::string::npos) << second.out;
}

TEST(CliCompare, BadMethodSpecIsBadInput) {
    const Outcome o = run_cli({"compare", example, "--methods", "cvode-bdf,warp-drive", "--rtol", "1e-4"});
    EXPECT_EQ(o.status, 2) << o.out;
    EXPECT_NE(o.out.find("warp-drive"), std::string::npos) << o.out;
}

}  // namespace
