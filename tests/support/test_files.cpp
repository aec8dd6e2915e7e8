#include "support/test_files.hpp"

#include "mesotherm/error.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

namespace mesotherm::testing {
namespace {

class ScratchCleanup : public ::testing::Environment {
public:
    explicit ScratchCleanup(std::filesystem::path dir) : dir_(std::move(dir)) {}
    void TearDown() override {
        if (!::testing::UnitTest::GetInstance()->Failed()) std::filesystem::remove_all(dir_);
    }

private:
    std::filesystem::path dir_;
};

}  // namespace

std::filesystem::path process_scratch(const std::string& prefix) {
    static std::map<std::string, std::filesystem::path> made;
    auto found = made.find(prefix);
    if (found != made.end()) return found->second;
    const std::filesystem::path dir =
        std::filesystem::path(::testing::TempDir()) / (prefix + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    ::testing::AddGlobalTestEnvironment(new ScratchCleanup(dir));
    return made.emplace(prefix, dir).first->second;
}

std::string slurp(const std::filesystem::path& path) {
    std::ifstream file(path);
    std::ostringstream text;
    text << file.rdbuf();
    return text.str();
}

std::string case_text_with(const std::filesystem::path& path, const std::string& from, const std::string& to) {
    std::string text = slurp(path);
    if (text.empty()) throw Error("cannot read " + path.string());
    const std::size_t at = text.find(from);
    if (at == std::string::npos) throw Error(path.string() + ": has no '" + from + "' to replace");
    return text.replace(at, from.size(), to);
}

std::string shell_quoted(const std::string& word) {
    std::string text = "'";
    for (char c : word) text += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return text + "'";
}

std::vector<std::string> toml_stems(const std::filesystem::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        if (entry.path().extension() == ".toml") names.push_back(entry.path().stem().string());
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace mesotherm::testing
